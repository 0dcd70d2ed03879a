"""Planning time on the project's tasks, and of incremental vs focused as irrelevant objects grow.

    python -m afford.benchmarks.planner [--seeds 20] [--tail-seeds 100] [--methods hand,learned]
        [--skip-toys] [--csv after.csv] [--baseline before.csv]

Part 1, the project's tasks (the issue's targets): Tasks 1-3 built exactly as an episode
builds them (scene, perception, samplers, streams), with ``--distractors`` extra objects
(default 20), planned with the focused algorithm; per task and method the median and the
maximum planning time over ``--seeds`` seeds, how many solved, and how many took over 5 s.
Targets (issue 10), each printed with "met" or "NOT met" under its row: Tasks 1 and 3 median
<= 0.1 s, Task 2 median <= 0.3 s and none over 5 s (over ``--tail-seeds`` seeds, 100 for the
target; by default ``--seeds``).

Part 2, toys (the scaling target): the 1-D blocker problem and the afford-shaped toys, with
0 .. 100 irrelevant objects; median time over ``--reps`` seeds, and the ratio
focused(100) / focused(0) (target <= 1.5, printed with its verdict; 100 seeds for the target).
Under the verdict: the ratio seed by seed (median, q1-q3), over the seeds that made as many
searches at both sizes, and of the CPU medians. Each seed is solved at every size in turn
(``--toy-order interleaved``), so a change in the machine's speed reaches both sizes alike.
Incremental is only run up to ``--incremental-max`` extra objects, since its grounding grows
quadratically.

``--csv PATH`` writes one row per solve (both parts); ``--report PATH`` prints the tables of such a
file without running anything; ``--baseline PATH`` reads such a file from
an earlier run (say, before a change) and prints, under each row, the baseline's median, maximum
and count over 5 s and the ratio of the medians (now / baseline, below 1 is faster).
Measure the baseline and the change back to back, in the same conditions.

Unsolved runs count as their full time. The machine's load shows in every number: run it on a
quiet machine, and compare medians and ratios, not single runs. Each solve's CPU time (this
process and its Fast Downward children) is recorded too (the CSV's ``cpu_s``, the tables' "cpu"
column): other jobs on the machine stretch wall-clock time far more than CPU time, so on a
loaded machine before/after ratios of CPU time are the steadier comparison.
"""

from __future__ import annotations

import argparse
import csv
import math
import resource
import statistics
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from afford.planner import Status, solve


@dataclass(frozen=True)
class Row:
    """One timed solve, as the CSV holds it."""

    part: str  # "task" or "toy"
    problem: str  # "task 2" or a toy's name
    method: str  # task: the sampler method; toy: the algorithm
    extra: int  # extra (irrelevant) objects
    seed: int
    time_s: float
    solved: bool
    searches: int
    cpu_s: float | None = None  # CPU seconds of this process and its children (None: not recorded)


OVER_S = 5.0  # the Task 2 tail criterion: no solve over this many seconds


@dataclass(frozen=True)
class Summary:
    median: float
    max: float
    over: int  # solves over OVER_S seconds
    n: int


def cpu_time() -> float:
    """CPU seconds used so far by this process and its finished children (Fast Downward)."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def median_cpu(rows: list[Row]) -> float:
    values = [r.cpu_s for r in rows if r.cpu_s is not None]
    return statistics.median(values) if values else math.nan


def summarize(times: list[float]) -> Summary:
    return Summary(statistics.median(times), max(times), sum(t > OVER_S for t in times), len(times))


def write_rows(path: Path, rows: list[Row]) -> None:
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(Row.__dataclass_fields__))
        writer.writeheader()
        for row in rows:
            writer.writerow(asdict(row))


def read_rows(path: Path) -> list[Row]:
    with open(path, newline="") as f:
        return [Row(r["part"], r["problem"], r["method"], int(r["extra"]), int(r["seed"]), float(r["time_s"]),
                    r["solved"] == "True", int(r["searches"]), float(r["cpu_s"]) if r.get("cpu_s") else None)
                for r in csv.DictReader(f)]  # fmt: skip


def baseline_times(rows: list[Row]) -> dict[tuple, list[float]]:
    """Wall times per cell ``(part, problem, method, extra)``, and CPU times under the key
    ``("cpu", part, problem, method, extra)`` (where recorded)."""
    out: dict[tuple, list[float]] = {}
    for r in rows:
        out.setdefault((r.part, r.problem, r.method, r.extra), []).append(r.time_s)
        if r.cpu_s is not None:
            out.setdefault(("cpu", r.part, r.problem, r.method, r.extra), []).append(r.cpu_s)
    return out


def baseline_line(now: Summary, before: list[float] | None, cpu: float = math.nan,
                  cpu_before: list[float] | None = None) -> str | None:  # fmt: skip
    """The baseline's figures for a row and the ratio of the medians (now / baseline), of the
    CPU times too where both runs recorded them."""
    if not before:
        return None
    b = summarize(before)
    ratio = now.median / b.median if b.median > 0 else float("nan")
    line = (f"  baseline: median {b.median:.3f}s, max {b.max:.2f}s, {b.over} over {OVER_S:g} s in {b.n}; "
            f"median now / baseline = {ratio:.2f}")  # fmt: skip
    if cpu_before and not math.isnan(cpu):
        cb = statistics.median(cpu_before)
        line += f"; cpu {cb:.3f}s, now / baseline = {cpu / cb if cb > 0 else float('nan'):.2f}"
    return line


# -- part 1: the project's tasks -------------------------------------------------------------
def task_problem(task: int, distractors: int, seed: int, method: str, models_dir: str | None):
    """The PDDLProblem an episode of (task, distractors, seed, method) plans (no execution)."""
    from afford.affordances.registry import make_sampler
    from afford.config import load_catalogue
    from afford.domain.problem import build_problem
    from afford.domain.scenes import generate
    from afford.domain.tasks import load_task, task_config_path
    from afford.experiments.episode import episode_rngs
    from afford.experiments.types import EpisodeSpec
    from afford.sim import World

    catalogue = load_catalogue()
    spec = EpisodeSpec(task=task, distractors=distractors, method=method, run=0, seed=seed,
                       models_dir=models_dir)  # fmt: skip
    config = load_task(task_config_path(task), catalogue).model_copy(update={"distractors": distractors})
    instance = generate(config, catalogue, seed=seed)
    world_rng, sampler_rng = episode_rngs(spec)
    sampler = make_sampler(method, world=config.world, models_dir=models_dir)
    with World(instance.scene, catalogue, config.world, rng=world_rng) as world:
        obs = world.perceive()
    return build_problem(instance, obs, sampler, config.world, rng=sampler_rng)


# issue 10's targets: (median seconds, at most this many episodes over 5 s) per task
TASK_TARGETS = {1: (0.1, None), 3: (0.1, None), 2: (0.3, 0)}
RATIO_TARGET = 1.5  # focused(100 extra) / focused(0 extra) on the toys


def target_line(what: str, value: float, limit: float, unit: str = "s") -> str:
    verdict = "met" if value <= limit else "NOT met"
    return f"  target {what} <= {limit:g}{unit}: {value:.3g}{unit} -> {verdict}"


def bench_tasks(
    tasks, methods, distractors: int, seeds: int, max_time: float, *, tail_seeds: int | None = None,
    rows: list[Row] | None = None, baseline: dict | None = None,
) -> None:  # fmt: skip
    rows = [] if rows is None else rows
    baseline = baseline or {}
    models_dir = None
    if "learned" in methods:
        from afford.affordances.models import ensure_models

        models_dir = str(ensure_models(None))
    tail = seeds if tail_seeds is None else tail_seeds
    print(f"Part 1: focused planning time, {distractors} extra objects, seeds 0..{seeds - 1} "
          f"(tasks with a tail target: 0..{tail - 1}); max_time {max_time:g} s")  # fmt: skip
    print(f"{'task':>4} {'method':<8} {'median':>8} {'max':>8} {'solved':>8} {'>5 s':>5} "
          f"{'searches (median)':>18} {'cpu (median)':>13}")  # fmt: skip
    for task in tasks:
        for method in methods:
            n = tail if TASK_TARGETS.get(task, (None, None))[1] is not None else seeds
            cell: list[Row] = []
            for seed in range(n):
                problem = task_problem(task, distractors, seed, method, models_dir)
                c0, t0 = cpu_time(), time.perf_counter()
                solution = solve(problem, "focused", max_time=max_time)
                elapsed, cpu = time.perf_counter() - t0, cpu_time() - c0
                ok = solution.stats.status is Status.SOLVED
                cell.append(Row("task", f"task {task}", method, distractors, seed, elapsed, ok,
                                solution.stats.search_calls, cpu))  # fmt: skip
            rows.extend(cell)
            print_task_row(task, method, cell, baseline)


def print_task_row(task: int, method: str, cell: list[Row], baseline: dict) -> None:
    """One row of part 1 (median, max, solved, over 5 s, searches), the baseline's figures and
    the ratio if ``baseline`` has the cell, and the cell's targets with their verdicts."""
    times = [r.time_s for r in cell]
    summary = summarize(times)
    solved = sum(r.solved for r in cell)
    searches = statistics.median(r.searches for r in cell)
    cpu = median_cpu(cell)
    print(f"{task:>4} {method:<8} {summary.median:7.3f}s {summary.max:7.2f}s "
          f"{solved:>4}/{len(cell):<3} {summary.over:>5} {searches:>18g} {cpu:12.3f}s", flush=True)  # fmt: skip
    key = ("task", f"task {task}", method, cell[0].extra)
    line = baseline_line(summary, baseline.get(key), cpu, baseline.get(("cpu", *key)))
    if line:
        print(line)
    if task in TASK_TARGETS:
        limit, max_over = TASK_TARGETS[task]
        print(target_line(f"Task {task} {method} median", summary.median, limit))
        if max_over is not None:
            print(target_line(f"Task {task} {method} episodes over 5 s", summary.over, max_over, unit=""))


def report(rows: list[Row], baseline: dict) -> None:
    """Print both parts from recorded rows (``--report``): the tables, targets and ratios."""
    cells: dict[tuple, list[Row]] = {}
    for r in rows:
        cells.setdefault((r.part, r.problem, r.method, r.extra), []).append(r)
    task_cells = [k for k in cells if k[0] == "task"]
    if task_cells:
        print("Part 1: focused planning time (from recorded solves)")
        print(f"{'task':>4} {'method':<8} {'median':>8} {'max':>8} {'solved':>8} {'>5 s':>5} "
              f"{'searches (median)':>18} {'cpu (median)':>13}")  # fmt: skip
        for key in task_cells:
            print_task_row(int(key[1].split()[-1]), key[2], cells[key], baseline)
    toys = sorted({k[1] for k in cells if k[0] == "toy"})
    if toys:
        print("Part 2: toys, focused median planning time (from recorded solves)")
    for name in toys:
        sizes = sorted(k[3] for k in cells if k[0] == "toy" and k[1] == name and k[2] == "focused")
        at = {n: statistics.median(r.time_s for r in cells[("toy", name, "focused", n)]) for n in sizes}
        for n in sizes:
            solved = sum(r.solved for r in cells[("toy", name, "focused", n)])
            line = f"{name:<16} {n:>5}  {at[n]:7.3f} s ({solved}/{len(cells[('toy', name, 'focused', n)])})"
            before = baseline.get(("toy", name, "focused", n))
            if before:
                b = statistics.median(before)
                line += f"   baseline {b:.3f} s, now / baseline = {at[n] / b if b > 0 else float('nan'):.2f}"
            print(line)
        if len(sizes) > 1:
            for line in ratio_lines(name, cells[("toy", name, "focused", sizes[0])],
                                    cells[("toy", name, "focused", sizes[-1])]):  # fmt: skip
                print(line)


# -- part 2: toys ----------------------------------------------------------------------------
def _one_d(n: int, seed: int):
    from afford.benchmarks.toys.one_d import make_problem, make_world

    return make_problem(make_world(n, seed=seed), seed=seed)


def _afford(goal: str):
    def build(n: int, seed: int):
        from afford.benchmarks.toys.afford_toy import make_problem, make_scene

        return make_problem(make_scene(n, seed=seed), goal, seed=seed)

    return build


PROBLEMS = {"1-D blocker": _one_d, "afford mid-air": _afford("midair"), "afford holding": _afford("holding")}


def solve_one(problem_builder, algorithm: str, n: int, seed: int, max_time: float, name: str) -> Row:
    """One timed solve of a toy (wall and CPU seconds, solved, searches)."""
    problem = problem_builder(n, seed)
    c0, t0 = cpu_time(), time.monotonic()
    solution = solve(problem, algorithm, max_time=max_time)
    wall, cpu = time.monotonic() - t0, cpu_time() - c0
    ok = solution.stats.status is Status.SOLVED
    return Row("toy", name, algorithm, n, seed, wall, ok, solution.stats.search_calls, cpu)


def toy_schedule(sizes: list[int], reps: int, order: str) -> list[tuple[int, int]]:
    """The (seed, size) solves of one toy, in the order they run.

    ``interleaved`` (the default): seed by seed, every size, the sizes' order reversed on odd
    seeds, so that a change in the machine's speed during the run (other jobs, on a shared
    machine) reaches every size alike. ``blocked``: every seed of one size, then the next size
    (how the benchmark ran until 2026-12-21; a 100-seed run of it timed mid-air's 100 extra
    objects 1.8x slower than an interleaved run did, on the same seeds with the same searches,
    its 0 extra alike: the machine had slowed between the blocks)."""
    if order == "blocked":
        return [(seed, n) for n in sizes for seed in range(reps)]
    return [(seed, n) for seed in range(reps) for n in (sizes if seed % 2 == 0 else sizes[::-1])]


def _quartiles(values: list[float]) -> tuple[float, float, float]:
    q1, q2, q3 = statistics.quantiles(values, n=4, method="inclusive") if len(values) > 1 else values * 3
    return q1, q2, q3


def ratio_lines(name: str, small: list[Row], large: list[Row]) -> list[str]:
    """The scaling target's verdict for a toy, and what stands behind it.

    The target (issue 10) is the ratio of the median times, focused(large) / focused(small). A
    toy's seeds are solved with different numbers of searches (its samples differ), so a median
    can fall between two groups of seeds; the lines under the verdict show the ratio seed by seed
    (the same seed at both sizes), the ratio of the CPU medians, and the per-seed ratio over the
    seeds that made as many searches at both sizes (where only the extra objects differ)."""
    n0, n1 = small[0].extra, large[0].extra
    t0, t1 = statistics.median(r.time_s for r in small), statistics.median(r.time_s for r in large)
    ratio = t1 / t0 if t0 > 0 else math.nan
    lines = [f"{name:<16} focused({n1}) / focused({n0}) = {ratio:.2f}",
             target_line(f"{name} focused({n1}) / focused({n0})", ratio, RATIO_TARGET, unit="x")]  # fmt: skip
    by_seed = {r.seed: r for r in small}
    pairs = [(by_seed[r.seed], r) for r in large if r.seed in by_seed and by_seed[r.seed].time_s > 0]
    if pairs:
        q1, q2, q3 = _quartiles([b.time_s / a.time_s for a, b in pairs])
        line = f"  per seed: median {q2:.2f} (q1-q3 {q1:.2f}-{q3:.2f}, n={len(pairs)})"
        same = [b.time_s / a.time_s for a, b in pairs if a.searches == b.searches]
        if same:
            line += f"; seeds with equal searches: {statistics.median(same):.2f} ({len(same)} of {len(pairs)})"
        c0, c1 = median_cpu(small), median_cpu(large)
        if not math.isnan(c0) and c0 > 0:
            line += f"; cpu medians {c1 / c0:.2f}"
        lines.append(line)
    return lines


def bench_toys(
    problems, sizes, reps: int, max_time: float, incremental_max: int, *, rows: list[Row] | None = None,
    baseline: dict | None = None, order: str = "interleaved",
) -> None:  # fmt: skip
    baseline = baseline or {}
    rows = [] if rows is None else rows
    print(f"Part 2: toys, median planning time over {reps} seeds (solved/{reps}); max_time {max_time:g} s; "
          f"sizes {order}")  # fmt: skip
    print(f"{'problem':<16} {'extra':>5}  {'incremental':>16}  {'focused':>16}")
    for name in problems:
        builder = PROBLEMS[name]
        cells: dict[tuple[str, int], list[Row]] = {}
        schedule = toy_schedule(sizes, reps, order)
        for i, (seed, n) in enumerate(schedule):
            print(f"  {name}: {i}/{len(schedule)} solves", end="\r", file=sys.stderr, flush=True)
            for algorithm in ("incremental", "focused") if n <= incremental_max else ("focused",):
                row = solve_one(builder, algorithm, n, seed, max_time, name)
                cells.setdefault((algorithm, n), []).append(row)
                rows.append(row)
        for n in sizes:
            line = f"{name:<16} {n:>5}  "
            for algorithm in ("incremental", "focused"):
                cell = cells.get((algorithm, n))
                if cell is None:
                    line += f"{'not run (capped)':>16}  "
                else:
                    t = statistics.median(r.time_s for r in cell)
                    line += f"{t:7.2f} s ({sum(r.solved for r in cell)}/{len(cell)})  "
            print(line.rstrip(), flush=True)
            before = baseline.get(("toy", name, "focused", n))
            if before:
                t, b = statistics.median(r.time_s for r in cells[("focused", n)]), statistics.median(before)
                print(f"  baseline focused: {b:.3f} s; now / baseline = {t / b if b > 0 else float('nan'):.2f}")
        if len(sizes) > 1:
            for line in ratio_lines(name, cells[("focused", sizes[0])], cells[("focused", sizes[-1])]):
                print(line)
    print(f"incremental is not run above {incremental_max} extra objects: its stream instances "
          "and the facts it hands Fast Downward grow quadratically with them.")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tasks", default="1,2,3")
    parser.add_argument("--methods", default="hand,learned")
    parser.add_argument("--distractors", type=int, default=20)
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--tail-seeds", type=int, default=None,
                        help="seeds for tasks with a tail target (Task 2: none over 5 s); 100 for the target")
    parser.add_argument("--csv", type=Path, default=None, help="write one row per solve here")
    parser.add_argument("--baseline", type=Path, default=None, help="a --csv file of an earlier run to compare with")
    parser.add_argument("--report", type=Path, default=None,
                        help="print the tables of a --csv file (with --baseline: the ratios) and run nothing")
    parser.add_argument("--task-max-time", type=float, default=60.0)
    parser.add_argument("--skip-tasks", action="store_true")
    parser.add_argument("--skip-toys", action="store_true")
    parser.add_argument("--reps", type=int, default=3)
    parser.add_argument("--sizes", default="0,10,30,100")
    parser.add_argument("--max-time", type=float, default=15.0)
    parser.add_argument("--incremental-max", type=int, default=10)
    parser.add_argument("--problems", default=",".join(PROBLEMS))
    parser.add_argument("--toy-order", choices=("interleaved", "blocked"), default="interleaved",
                        help="interleaved: each seed at every size in turn (default); blocked: all seeds of "
                        "one size, then the next (the order before 2026-12-21)")
    args = parser.parse_args(argv)
    for name in ("baseline", "report"):
        path = getattr(args, name)
        if path is not None and not Path(path).is_file():
            parser.error(f"--{name} {path}: no such file (a --csv file of an earlier run)")
    rows: list[Row] = []
    baseline = baseline_times(read_rows(args.baseline)) if args.baseline else {}
    if args.report is not None:
        report(read_rows(args.report), baseline)
        return
    try:
        if not args.skip_tasks:
            bench_tasks([int(t) for t in args.tasks.split(",")], args.methods.split(","), args.distractors,
                        args.seeds, args.task_max_time, tail_seeds=args.tail_seeds, rows=rows,
                        baseline=baseline)  # fmt: skip
        if not args.skip_toys:
            bench_toys(args.problems.split(","), [int(s) for s in args.sizes.split(",")], args.reps,
                       args.max_time, args.incremental_max, rows=rows, baseline=baseline,
                       order=args.toy_order)  # fmt: skip
    finally:
        if args.csv is not None:
            write_rows(args.csv, rows)
            print(f"{len(rows)} solves written to {args.csv}")


if __name__ == "__main__":
    main()
