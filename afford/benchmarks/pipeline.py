"""Wall time of the whole pipeline: `afford learn` + `afford evaluate --task all` (paper config).

    python -m afford.benchmarks.pipeline [--config paper] [--workers 2] [--task T] [--runs N]
                                         [--executor local|ray|both]

With `--executor both`, the same sweep is evaluated once per executor (fresh run directories, the
same models) and the Ray/local time ratio is printed, with whether the episodes are identical
(timings aside).

Both commands run as a user runs them (subprocesses, fresh temp directories), and the episode
records are then summed to say where the time went: scene build, planning, physics.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from afford.experiments.config import DEFAULT_CONFIG


def timed(cmd: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


TIMINGS = ("planning_time_s", "execution_time_s", "scene_time_s", "wall_time_s")


def read_episodes(out: Path) -> list[dict]:
    episodes = [json.loads(line) for line in (out / "episodes.jsonl").read_text().splitlines()]
    return sorted(episodes, key=lambda e: (e["task"], e["distractors"], e["method"], e["run"]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default=str(DEFAULT_CONFIG))
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--task", default=None, help="1, 2, 3 or all (default: the config's)")
    parser.add_argument("--runs", type=int, default=None, help="runs per cell (default: the config's)")
    parser.add_argument("--executor", choices=("local", "ray", "both"), default="local")
    parser.add_argument("--models", default=None, help="use these models (skips and does not time `afford learn`)")
    args = parser.parse_args()
    afford = [sys.executable, "-m", "afford.cli"]
    executors = ("local", "ray") if args.executor == "both" else (args.executor,)
    extra = [*(["--task", args.task] if args.task else []), *(["--runs", str(args.runs)] if args.runs else [])]
    with tempfile.TemporaryDirectory() as tmp:
        models = Path(args.models) if args.models else Path(tmp) / "models"
        learn_s = 0.0 if args.models else timed([*afford, "learn", "--out", str(models)])
        times: dict[str, float] = {}
        runs: dict[str, list[dict]] = {}
        for executor in executors:
            out = Path(tmp) / f"run-{executor}"
            times[executor] = timed([*afford, "evaluate", "--config", args.config, "--workers", str(args.workers),
                                     "--models", str(models), "--out", str(out), "--executor", executor, *extra])
            runs[executor] = read_episodes(out)
    episodes = runs[executors[0]]
    print(f"afford learn:              {learn_s:7.1f} s")
    for executor in executors:
        print(f"afford evaluate (w={args.workers}, {executor:5s}): {times[executor]:7.1f} s   "
              f"({len(runs[executor])} episodes)")
    print(f"total:                     {learn_s + sum(times.values()):7.1f} s")
    if len(executors) == 2:
        local, ray = ([{k: v for k, v in e.items() if k not in TIMINGS} for e in runs[x]] for x in executors)
        differ = [(a, b) for a, b in zip(local, ray, strict=True) if a != b]
        print(f"ray / local evaluate time: {times['ray'] / times['local']:7.2f}x   "
              f"(episodes identical, timings aside: {len(local) - len(differ)} of {len(local)})")
        for a, b in differ:
            print(f"  differs: task {a['task']}, {a['distractors']} extra, {a['method']}, run {a['run']}: "
                  f"local {a['success']} ({a['reason'][:50]}) / ray {b['success']} ({b['reason'][:50]})")
    print()
    print("where an episode's time goes (summed over episodes, so > wall time with 2 workers):")
    total = {k: sum(e.get(k) or 0.0 for e in episodes) for k in ("scene_time_s", "planning_time_s", "execution_time_s", "wall_time_s")}
    for key, label in (("scene_time_s", "scene build + perceive"), ("planning_time_s", "planning"),
                       ("execution_time_s", "execution (physics)")):
        share = total[key] / total["wall_time_s"] if total["wall_time_s"] else float("nan")
        print(f"  {label:24s} {total[key]:8.1f} s  ({share:5.1%} of episode wall time)")
    print()
    print("median planning time per cell (s):")
    cells: dict[tuple, list[float]] = {}
    for e in episodes:
        cells.setdefault((e["task"], e["distractors"], e["method"]), []).append(e.get("planning_time_s") or 0.0)
    for key in sorted(cells):
        print(f"  task {key[0]}, {key[1]:3d} extra, {key[2]:8s} {statistics.median(cells[key]):6.2f}")


if __name__ == "__main__":
    main()
