"""afford.planner side by side with PDDLStream itself (caelan/pddlstream, installed outside the
project as docs/pddlstream.md describes).

    python -m afford.benchmarks.pddlstream [--reps 5] [--max-time 20] [--examples NAME,...]
        [--tasks 1,2,3] [--methods hand,learned] [--seeds 10] [--distractors 20] [--out DIR]

Part 1, PDDLStream's own examples: each example's problem is built by PDDLStream's own
``examples/*/run.py`` and solved with the keywords its ``main()`` passes, once by PDDLStream and
once by afford.planner. For afford the example files are copied to a temporary directory with
their ``pddlstream`` import lines pointed at ``afford.planner`` and nothing else changed (the
porting check), so both planners solve the same problem with the same streams.

Part 2, the project's Tasks 1-3: the PDDLProblem an episode builds (afford/domain's problem
builder, the method's samplers, the seed; :func:`afford.benchmarks.planner.task_problem`), handed
to PDDLStream with each stream wrapped by PDDLStream's own adapter of the same kind.

Every (planner, problem, algorithm) runs in its own subprocess, each repetition in a fresh
working directory (PDDLStream writes ``temp/`` and ``statistics/`` there and reads them back).
Only ``solve()`` is timed. Global ``random``/``numpy.random`` are seeded with the repetition
number before each build (PDDLStream's examples sample from them), so repetition r of both
planners sees the same samples. An unsolved run counts as its full time; the table gives medians
and the ratio median(PDDLStream) / median(afford): above 1 means afford is faster. The machine's
load shows in every number; compare ratios. Writes ``examples.csv`` and ``tasks.csv`` in --out.

Skips, with a message, when PDDLStream or its Fast Downward build is missing. Nothing in
the package or the tests imports this module.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

HOME = Path(os.environ.get("PDDLSTREAM_HOME", "/work/ext/pddlstream"))
REPO = Path(__file__).resolve().parents[2]
MARK = "@@afford-bench@@"

# example -> (module, problem expression, solve keywords expression) as each example's main()
# builds and solves it; evaluated with the example's module as ``m`` (its imported names in it)
EXAMPLES: dict[str, tuple[str, str, str]] = {
    "discrete_tamp": ("examples.discrete_tamp.run", "m.pddlstream_from_tamp(m.get_shift_one_problem())",
                      "dict(unit_costs=False)"),
    "blocksworld": ("examples.blocksworld.run", "m.get_problem()", "dict(unit_costs=False, planner='lmcut-astar')"),
    "continuous_tamp": (
        "examples.continuous_tamp.run",
        "m.pddlstream_from_tamp({f.__name__: f for f in m.PROBLEMS}['tight'](2))",
        "dict(stream_info={"
        "'s-region': m.StreamInfo(defer_fn=m.defer_shared), 's-grasp': m.StreamInfo(defer_fn=m.defer_shared),"
        "'s-ik': m.StreamInfo(defer_fn=m.get_defer_all_unbound(inputs='?g')),"
        "'s-motion': m.StreamInfo(defer_fn=m.get_defer_any_unbound()),"
        "'t-cfree': m.StreamInfo(defer_fn=m.get_defer_any_unbound(), eager=False, verbose=False),"
        "'t-region': m.StreamInfo(eager=True, p_success=0),"
        "'dist': m.FunctionInfo(eager=False, defer_fn=m.get_defer_any_unbound(), opt_fn=lambda q1, q2: m.MOVE_COST)},"
        "constraints=m.PlanConstraints(skeletons=None, exact=True, max_cost=m.INF), planner='max-astar',"
        "max_planner_time=10, unit_costs=False, success_cost=m.INF, unit_efforts=True,"
        "effort_weight=1. / m.get_cost_scale(), search_sample_ratio=1, max_iterations=m.INF)",
    ),
    "counting": ("examples.advanced.counting.run", "m.get_problem1()",
                 "dict(stream_info={'increment': m.StreamInfo(p_success=0.01, overhead=1),"
                 "'decrement': m.StreamInfo(p_success=1, overhead=1)}, planner='max-astar', effort_weight=1)"),
    "fluent": ("examples.advanced.fluent.run", "m.get_pddlstream_problem()", "dict(unit_costs=False)"),
    "adl": ("examples.advanced.adl.run", "m.get_problem1()", "dict(unit_costs=False)"),
    "defer": ("examples.advanced.defer.run", "m.get_pddlstream()",
              "dict(stream_info={'motion': m.StreamInfo(defer_fn=m.defer_unique)}, replan_actions={'pick'})"),
}  # fmt: skip

# run in a subprocess: {"planner", "root", "kind", "reps", "max_time", "algorithm", ...} on argv[1]
RUNNER = r"""
import importlib, json, os, random, sys, tempfile, time, traceback
import numpy as np
job = json.loads(sys.argv[1])
sys.path[:0] = job["path"]
MARK = job["mark"]
if job["planner"] == "pddlstream":
    from pddlstream.algorithms.meta import solve
else:
    from afford.planner import solve

def task_problem(rep):
    from afford.benchmarks.planner import task_problem as build
    problem = build(job["task"], job["distractors"], job["seeds"][rep], job["method"], job["models_dir"])
    if job.get("blind_motion"):
        from afford.planner import PDDLProblem as P
        text = problem.stream_pddl.read_text() if hasattr(problem.stream_pddl, "read_text") else problem.stream_pddl
        assert text.count(":fluents (AtPose)") == 1, "stream.pddl's plan-motion changed"
        problem = P(problem.domain_pddl, problem.constant_map, text.replace(":fluents (AtPose)", ""),
                    problem.stream_map, problem.init, problem.goal)
    if job["planner"] == "afford":
        return problem
    from afford.planner.streams import StreamFn, StreamKind
    from pddlstream.language import generator as g
    from pddlstream.language.constants import PDDLProblem
    wrap = {StreamKind.GENERATOR: g.from_gen_fn, StreamKind.FUNCTION: g.from_fn,
            StreamKind.LIST_FUNCTION: g.from_list_fn, StreamKind.TEST: g.from_test,
            StreamKind.SAMPLER: g.from_sampler}
    streams = {name: (wrap[fn.kind](fn.fn) if isinstance(fn, StreamFn) else fn)
               for name, fn in dict(problem.stream_map).items()}
    read = lambda x: x.read_text() if hasattr(x, "read_text") else x
    return PDDLProblem(read(problem.domain_pddl), dict(problem.constant_map), read(problem.stream_pddl),
                       streams, list(problem.init), problem.goal)

for rep in range(job["reps"]):
    random.seed(rep); np.random.seed(rep)
    os.chdir(tempfile.mkdtemp(prefix="bench-"))
    out = {"rep": rep}
    try:
        if job["kind"] == "example":
            m = importlib.import_module(job["module"])
            problem = eval(job["problem"], {"m": m})
            kwargs = eval(job["kwargs"], {"m": m})
        else:
            problem, kwargs = task_problem(rep), {}
        t0 = time.perf_counter()
        solution = solve(problem, algorithm=job["algorithm"], max_time=job["max_time"], **kwargs)
        out["time"] = time.perf_counter() - t0
        plan, cost = solution[0], solution[1]
        out.update(solved=plan is not None, length=None if plan is None else len(plan),
                   cost=None if plan is None else float(cost))
    except BaseException as exc:
        out.update(solved=False, error=f"{type(exc).__name__}: {str(exc)[:300]}",
                   where=traceback.format_exc().strip().splitlines()[-3][:200])
        out.setdefault("time", None)
    print(MARK + json.dumps(out), flush=True)
"""


@dataclass(frozen=True)
class Runs:
    """The repetitions of one (planner, problem, algorithm)."""

    times: tuple[float, ...]
    solved: int
    reps: int
    lengths: tuple[int, ...]
    costs: tuple[float, ...]
    errors: tuple[str, ...]

    @property
    def median(self) -> float | None:
        return statistics.median(self.times) if self.times else None


def installed() -> str | None:
    """Why PDDLStream cannot run here, or None when it can."""
    if not (HOME / "pddlstream" / "algorithms" / "meta.py").exists():
        return f"PDDLStream is not installed at {HOME} (set PDDLSTREAM_HOME; see docs/pddlstream.md)"
    if not (HOME / "downward" / "builds" / "release" / "bin" / "downward").exists():
        return f"PDDLStream's Fast Downward is not built in {HOME / 'downward'} (see docs/pddlstream.md)"
    return None


def port_examples(dst: Path) -> Path:
    """PDDLStream's examples copied to ``dst/examples`` with every ``from pddlstream... import``
    line pointed at ``afford.planner`` (nothing else changed); returns ``dst``."""
    shutil.copytree(HOME / "examples", dst / "examples")
    pattern = re.compile(r"^(\s*)from pddlstream(\.[\w.]+)? import ", re.M)
    for path in (dst / "examples").rglob("*.py"):
        text = path.read_text()
        ported = pattern.sub(r"\1from afford.planner import ", text)
        if ported != text:
            path.write_text(ported)
    return dst


def run_job(job: dict, timeout: float) -> Runs:
    job = {**job, "mark": MARK}
    env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONHASHSEED": "0"}
    try:
        proc = subprocess.run([sys.executable, "-c", RUNNER, json.dumps(job)], capture_output=True, text=True,
                              timeout=timeout, env=env, stdin=subprocess.DEVNULL)  # fmt: skip
        lines = [json.loads(x[len(MARK):]) for x in proc.stdout.splitlines() if x.startswith(MARK)]
        crash = [] if lines else [f"exit {proc.returncode}: {proc.stderr.strip().splitlines()[-1:]}"]
    except subprocess.TimeoutExpired:
        lines, crash = [], [f"subprocess over {timeout:.0f} s (killed)"]
    return Runs(
        times=tuple(x["time"] for x in lines if x.get("time") is not None and "error" not in x),
        solved=sum(bool(x.get("solved")) for x in lines),
        reps=job["reps"],
        lengths=tuple(x["length"] for x in lines if x.get("length") is not None),
        costs=tuple(x["cost"] for x in lines if x.get("cost") is not None),
        errors=tuple(dict.fromkeys([x["error"] for x in lines if "error" in x] + crash)),
    )


def _fmt(value: float | None, spec: str = ".3f") -> str:
    return "-" if value is None else format(value, spec)


def _median(values) -> float | None:
    return statistics.median(values) if values else None


def ratio(pds: Runs, ours: Runs) -> float | None:
    if pds.median is None or not ours.median:
        return None
    return pds.median / ours.median


def compare(rows: list[dict], label: str, jobs, timeout: float, extra: str | None = None) -> None:
    """Run each (problem, algorithm) under both planners (and ``extra``, a third afford variant,
    where a job has one); print one line each; append to rows."""
    head = f"{label:<34} {'alg':<9} {'PDDLStream':>22} {'afford':>22} {'ratio':>6}"
    print(head + (f" {extra:>22}" if extra else ""))
    print(f"{'':<34} {'':<9} {'solved median len':>22} {'solved median len':>22}")
    for name, algorithm, pds_job, our_job, *more in jobs:
        pds, ours = run_job(pds_job, timeout), run_job(our_job, timeout)
        third = run_job(more[0], timeout) if more else None
        r = ratio(pds, ours)
        cells = []
        for runs in (pds, ours, third):
            if runs is not None:
                cells.append(f"{runs.solved:>2}/{runs.reps:<2} {_fmt(runs.median):>8}s "
                             f"{_fmt(_median(runs.lengths), 'g'):>4}")  # fmt: skip
        line = f"{name:<34} {algorithm:<9} {cells[0]:>22} {cells[1]:>22} {_fmt(r, '.2f'):>6}"
        print(line + (f" {cells[2]:>22}" if third is not None else ""), flush=True)
        for who, runs in (("PDDLStream", pds), ("afford", ours), (extra, third)):
            for err in runs.errors if runs is not None else ():
                print(f"    {who}: {err}")
        rows.append({
            "problem": name, "algorithm": algorithm, "reps": pds.reps,
            "pddlstream_solved": pds.solved, "pddlstream_median_s": pds.median,
            "pddlstream_length": _median(pds.lengths), "pddlstream_cost": _median(pds.costs),
            "afford_solved": ours.solved, "afford_median_s": ours.median,
            "afford_length": _median(ours.lengths), "afford_cost": _median(ours.costs),
            "ratio_pddlstream_over_afford": r,
            "pddlstream_errors": " | ".join(pds.errors), "afford_errors": " | ".join(ours.errors),
            **({} if third is None else {
                "extra": extra, "extra_solved": third.solved, "extra_median_s": third.median,
                "extra_length": _median(third.lengths), "extra_errors": " | ".join(third.errors)}),
        })  # fmt: skip


def write_csv(rows: list[dict], path: Path) -> None:
    if not rows:
        return
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    print(f"wrote {path}")


def bench_examples(names, algorithms, reps: int, max_time: float, out: Path) -> None:
    rows: list[dict] = []
    with tempfile.TemporaryDirectory(prefix="afford-ported-") as tmp:
        ported = port_examples(Path(tmp))
        jobs = []
        for name in names:
            module, problem, kwargs = EXAMPLES[name]
            base = {"kind": "example", "module": module, "problem": problem, "kwargs": kwargs, "reps": reps,
                    "max_time": max_time}  # fmt: skip
            for algorithm in algorithms:
                jobs.append((name, algorithm,
                             {**base, "planner": "pddlstream", "algorithm": algorithm, "path": [str(HOME)]},
                             {**base, "planner": "afford", "algorithm": algorithm,
                              "path": [str(ported), str(REPO)]}))  # fmt: skip
        print(f"Part 1: PDDLStream's examples, {reps} repetitions, max_time {max_time:g} s")
        compare(rows, "example", jobs, timeout=reps * (max_time + 30) + 60)
    write_csv(rows, out / "examples.csv")


def bench_tasks(tasks, methods, algorithms, seeds: int, distractors: int, max_time: float, out: Path,
                models: Path) -> None:
    models_dir = str(models) if "learned" in methods else None
    rows: list[dict] = []
    jobs = []
    for task in tasks:
        for method in methods:
            base = {"kind": "task", "task": task, "method": method, "distractors": distractors,
                    "seeds": list(range(seeds)), "models_dir": models_dir, "reps": seeds, "max_time": max_time}  # fmt: skip
            for algorithm in algorithms:
                both = {**base, "algorithm": algorithm, "blind_motion": True}
                jobs.append((f"Task {task}, {distractors} extra, {method}", algorithm,
                             {**both, "planner": "pddlstream", "path": [str(HOME), str(REPO)]},
                             {**both, "planner": "afford", "path": [str(REPO)]},
                             {**both, "blind_motion": False, "planner": "afford", "path": [str(REPO)]}))  # fmt: skip
    print(f"\nPart 2: the project's tasks, seeds 0..{seeds - 1}, max_time {max_time:g} s (models: {models_dir})")
    print("PDDLStream refuses the project's stream.pddl as it is ('Fluent streams certified facts cannot be "
          "domain facts': plan-motion's Traj feeds test-cfree-traj-pose), so both planners get it with "
          "plan-motion's ':fluents (AtPose)' removed (a motion blind to movable objects, checked by "
          "test-cfree-traj-pose, as in PDDLStream's examples); the last column is afford on the file as "
          "episodes use it.")
    compare(rows, "problem", jobs, timeout=seeds * (max_time + 30) + 60, extra="afford, project file")
    write_csv(rows, out / "tasks.csv")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--reps", type=int, default=5, help="repetitions per example (>= 5 for medians)")
    parser.add_argument("--max-time", type=float, default=20.0, help="solve()'s max_time, both planners")
    parser.add_argument("--examples", default=",".join(EXAMPLES), help="comma-separated; '' for none")
    parser.add_argument("--algorithms", default="adaptive,focused")
    parser.add_argument("--tasks", default="1,2,3", help="comma-separated; '' for none")
    parser.add_argument("--methods", default="hand,learned")
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--distractors", type=int, default=20)
    parser.add_argument("--models", type=Path, default=REPO / "results" / "paper" / "models",
                        help="the learned models (default: the shipped reference models)")
    parser.add_argument("--out", type=Path, default=Path(tempfile.gettempdir()) / "afford-pddlstream")
    args = parser.parse_args(argv)
    why = installed()
    if why is not None:
        print(f"skipped: {why}")
        return 0
    algorithms = [a for a in args.algorithms.split(",") if a]
    names = [n for n in args.examples.split(",") if n]
    unknown = [n for n in names if n not in EXAMPLES]
    if unknown:
        parser.error(f"unknown example(s) {', '.join(unknown)}; choose from {', '.join(EXAMPLES)}")
    if names:
        bench_examples(names, algorithms, args.reps, args.max_time, args.out)
    tasks = [int(t) for t in args.tasks.split(",") if t]
    if tasks:
        bench_tasks(tasks, [m for m in args.methods.split(",") if m], algorithms, args.seeds, args.distractors,
                    args.max_time, args.out, args.models)  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
