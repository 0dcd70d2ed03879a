"""Wall time of the whole pipeline: `afford learn` + `afford evaluate --task all` (paper config).

    python -m afford.benchmarks.pipeline [--config afford/configs/experiments/paper.yaml] [--workers 2]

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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default=str(DEFAULT_CONFIG))
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    afford = [sys.executable, "-m", "afford.cli"]
    with tempfile.TemporaryDirectory() as tmp:
        models, out = Path(tmp) / "models", Path(tmp) / "run"
        learn_s = timed([*afford, "learn", "--out", str(models)])
        evaluate_s = timed([*afford, "evaluate", "--config", args.config, "--workers", str(args.workers),
                            "--models", str(models), "--out", str(out)])
        episodes = [json.loads(line) for line in (out / "episodes.jsonl").read_text().splitlines()]
    print(f"afford learn:              {learn_s:7.1f} s")
    print(f"afford evaluate (w={args.workers}):     {evaluate_s:7.1f} s   ({len(episodes)} episodes)")
    print(f"total:                     {learn_s + evaluate_s:7.1f} s")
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
