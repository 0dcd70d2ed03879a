"""Wall time of the whole pipeline, against issue 11's targets (2 cores).

    python -m afford.benchmarks.pipeline [--config paper] [--workers 2] [--task T] [--runs N]
                                         [--executor local|ray|both] [--models DIR] [--repeat K]
                                         [--hundred extrapolate|measure|skip]

It runs the commands as a user runs them (subprocesses, fresh temporary directories):
`afford learn` (unless `--models` is given: then learning is neither run nor timed), then
`afford evaluate` of the config (the paper table, 10 runs a cell) K times per executor, and
prints the median of each time, then every target and whether it is met:

- learn + the paper table at 10 runs a cell: <= 60 s;
- the paper table at 100 runs a cell: <= 10 min, measured (`--hundred measure`, one more
  evaluation at 100 runs a cell) or extrapolated from the 10-run evaluation (the default): the
  harness's fixed cost (start-up and writing, the evaluation's wall time less the episodes' own
  time shared by the workers) plus 100/runs times the episodes' time;
- Ray with the same number of local workers within 1.3x of the local executor (`--executor both`).

With `--task` the sweep is not the paper table's, and the targets are printed as "n/a (not the
paper sweep)" beside the figures; with fewer `--runs` than the config's (every cell, fewer runs) the
10-run and 100-run figures are extrapolated the same way. Then the episode records of the first local run are
summed to say where an episode's time goes (scene build, planning, execution), and what the
harness spends around them.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

from afford.experiments.config import DEFAULT_CONFIG, load_experiment_config

TIMINGS = ("planning_time_s", "execution_time_s", "scene_time_s", "wall_time_s")
LEARN_AND_TABLE_S = 60.0  # learn + the paper table at 10 runs a cell
HUNDRED_RUNS_S = 600.0  # the paper table at 100 runs a cell
RAY_RATIO = 1.3  # ray / local evaluation time, 2 workers each


@dataclass(frozen=True)
class Evaluation:
    """One `afford evaluate` run: its wall time and its episode records."""

    wall_s: float
    episodes: list[dict]

    @property
    def episode_s(self) -> float:
        return sum(e.get("wall_time_s") or 0.0 for e in self.episodes)

    def overhead_s(self, workers: int) -> float:
        """Wall time not spent in episodes, with the episodes' time shared by the workers:
        process and worker start-up, model loading in the parent, tables and plots."""
        return max(0.0, self.wall_s - self.episode_s / workers)


@dataclass(frozen=True)
class Target:
    name: str
    value: float | None  # None: not measured
    limit: float
    unit: str  # "s" or "x"
    applies: bool = True  # False when the sweep run is not the one the target is about

    @property
    def verdict(self) -> str:
        if self.value is None:
            return "not measured"
        if not self.applies:
            return "n/a (not the paper sweep)"
        return "MET" if self.value <= self.limit else "NOT MET"

    def line(self) -> str:
        value = "-" if self.value is None else f"{self.value:.2f}x" if self.unit == "x" else f"{self.value:.1f} s"
        limit = f"<= {self.limit:g}{'x' if self.unit == 'x' else ' s'}"
        return f"  {self.name:52s} {value:>10s}  {limit:>9s}  {self.verdict}"


def timed(cmd: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0


def read_episodes(out: Path) -> list[dict]:
    episodes = [json.loads(line) for line in (out / "episodes.jsonl").read_text().splitlines()]
    return sorted(episodes, key=lambda e: (e["task"], e["distractors"], e["method"], e["run"]))


def evaluate(afford: list[str], args, models: Path, out: Path, executor: str, runs: int | None) -> Evaluation:
    extra = [*(["--task", args.task] if args.task else []), *(["--runs", str(runs)] if runs else [])]
    wall = timed([*afford, "evaluate", "--config", args.config, "--workers", str(args.workers),
                  "--models", str(models), "--out", str(out), "--executor", executor, *extra])
    return Evaluation(wall, read_episodes(out))


def median(values: list[float]) -> float:
    return statistics.median(values)


def _spread(values: list[float]) -> str:
    return f" (median of {len(values)}: {', '.join(f'{v:.1f}' for v in values)})" if len(values) > 1 else ""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", default=str(DEFAULT_CONFIG))
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--task", default=None, help="1-5 or all (default: the config's)")
    parser.add_argument("--runs", type=int, default=None, help="runs per cell (default: the config's)")
    parser.add_argument("--executor", choices=("local", "ray", "both"), default="local")
    parser.add_argument("--models", default=None, help="use these models (skips and does not time `afford learn`)")
    parser.add_argument("--repeat", type=int, default=1, help="evaluations per executor (medians are reported)")
    parser.add_argument("--hundred", choices=("extrapolate", "measure", "skip"), default="extrapolate",
                        help="the 100-runs-a-cell figure: extrapolated from the 10-run evaluation, or measured")
    args = parser.parse_args()
    afford = [sys.executable, "-m", "afford.cli"]
    executors = ("local", "ray") if args.executor == "both" else (args.executor,)
    config_runs = load_experiment_config(args.config).runs
    runs = args.runs or config_runs
    paper_sweep = args.task is None and args.runs in (None, config_runs) and Path(args.config).stem == "paper"
    with tempfile.TemporaryDirectory() as tmp:
        models = Path(args.models) if args.models else Path(tmp) / "models"
        learn_s = None if args.models else timed([*afford, "learn", "--out", str(models)])
        evaluations: dict[str, list[Evaluation]] = {}
        for executor in executors:
            evaluations[executor] = [evaluate(afford, args, models, Path(tmp) / f"run-{executor}-{i}", executor, args.runs)
                                     for i in range(args.repeat)]
        hundred_measured = None
        if args.hundred == "measure" and "local" in executors:
            hundred_measured = evaluate(afford, args, models, Path(tmp) / "run-100", "local", 100)

    first = evaluations[executors[0]][0]
    walls = {x: [e.wall_s for e in evs] for x, evs in evaluations.items()}
    print(f"afford learn:                 {'not run (--models)' if learn_s is None else f'{learn_s:7.1f} s'}")
    for executor in executors:
        print(f"afford evaluate (w={args.workers}, {executor:5s}): {median(walls[executor]):7.1f} s   "
              f"({len(first.episodes)} episodes, {runs} runs a cell){_spread(walls[executor])}")
    if hundred_measured is not None:
        print(f"afford evaluate, 100 runs a cell: {hundred_measured.wall_s:7.1f} s   "
              f"({len(hundred_measured.episodes)} episodes)")

    local = evaluations.get("local")
    table_s = median(walls["local"]) if local else None
    overhead = median([e.overhead_s(args.workers) for e in local]) if local else None
    episodes_share = median([e.episode_s / args.workers for e in local]) if local else None
    if hundred_measured is not None:
        hundred, hundred_name = hundred_measured.wall_s, "paper table at 100 runs a cell (measured)"
    elif local and args.hundred == "extrapolate":
        hundred = overhead + episodes_share * 100 / runs
        hundred_name = "paper table at 100 runs a cell (extrapolated)"
    else:
        hundred, hundred_name = None, "paper table at 100 runs a cell"
    ratio = median(walls["ray"]) / median(walls["local"]) if len(executors) == 2 else None
    learn_and_table = (learn_s or 0.0) + table_s if table_s is not None and learn_s is not None else None
    full = args.task is None and Path(args.config).stem == "paper"  # every cell, maybe fewer runs
    if not paper_sweep and full and local and runs < config_runs:  # a quicker sweep: scale it up
        table_s = overhead + episodes_share * config_runs / runs
        learn_and_table = (learn_s or 0.0) + table_s if learn_s is not None else None
        paper_sweep, table_name = True, f"paper table at {config_runs} runs a cell (extrapolated from {runs})"
    else:
        table_name = "paper table at 10 runs a cell (models given)"
    targets = [
        Target("learn + paper table at 10 runs a cell", learn_and_table, LEARN_AND_TABLE_S, "s", paper_sweep),
        Target(table_name, table_s, LEARN_AND_TABLE_S, "s", paper_sweep),
        Target(hundred_name, hundred, HUNDRED_RUNS_S, "s", paper_sweep),
        Target(f"ray / local evaluate time ({args.workers} workers)", ratio, RAY_RATIO, "x"),
    ]
    print()
    print("targets (issue 11, 2 cores):")
    for target in targets:
        print(target.line())
    if hundred is not None and hundred_measured is None:
        print(f"  (extrapolated: {overhead:.1f} s of harness overhead + 100/{runs} x {episodes_share:.1f} s of "
              "episodes per worker; assumes later runs cost what the first ones did)")

    if ratio is not None:
        plain = [[{k: v for k, v in e.items() if k not in TIMINGS} for e in evaluations[x][0].episodes] for x in executors]
        differ = [(a, b) for a, b in zip(*plain, strict=True) if a != b]
        print(f"  ray episodes identical to local ones, timings aside: {len(plain[0]) - len(differ)} of {len(plain[0])}")
        for a, b in differ:
            print(f"    differs: task {a['task']}, {a['distractors']} extra, {a['method']}, run {a['run']}: "
                  f"local {a['success']} ({a['reason'][:50]}) / ray {b['success']} ({b['reason'][:50]})")

    print()
    episodes = first.episodes
    total = {k: sum(e.get(k) or 0.0 for e in episodes) for k in TIMINGS}
    print(f"where the time goes ({executors[0]}, first evaluation; episode times summed over "
          f"{args.workers} workers, so > wall time):")
    for key, label in (("scene_time_s", "scene: configs, models, world build, perceive"),
                       ("planning_time_s", "planning"), ("execution_time_s", "execution (physics)")):
        share = total[key] / total["wall_time_s"] if total["wall_time_s"] else float("nan")
        print(f"  {label:46s} {total[key]:8.1f} s  ({share:5.1%} of episode time)")
    rest = total["wall_time_s"] - sum(total[k] for k in ("scene_time_s", "planning_time_s", "execution_time_s"))
    print(f"  {'other in-episode (problem building, judging)':46s} {rest:8.1f} s")
    print(f"  {'harness: start-up, writing (wall - episodes/w)':46s} {first.overhead_s(args.workers):8.1f} s of wall time")
    print()
    print("median time per episode, by cell (s): planning / whole episode")
    cells: dict[tuple, list[dict]] = {}
    for e in episodes:
        cells.setdefault((e["task"], e["distractors"], e["method"]), []).append(e)
    for key in sorted(cells):
        rows = cells[key]
        print(f"  task {key[0]}, {key[1]:3d} extra, {key[2]:8s} {median([e.get('planning_time_s') or 0.0 for e in rows]):6.2f}"
              f" / {median([e.get('wall_time_s') or 0.0 for e in rows]):6.2f}")


if __name__ == "__main__":
    main()
