"""Planning time of incremental vs focused as irrelevant objects are added.

    python -m afford.benchmarks.planner [--reps 3] [--sizes 0,10,30,100]

Problems: the 1-D blocker problem (8 steps) and the afford-shaped toy with the mid-air goal
(a support must be dropped under the goal first, 8 steps). Each cell is the median wall time
over ``reps`` seeds; unsolved runs count as the time limit. Incremental is only run up to
``--incremental-max`` extra objects, since its grounding grows quadratically.
"""

from __future__ import annotations

import argparse
import statistics
import time

from afford.planner import Status, solve


def _one_d(n: int, seed: int):
    from tests.planner.one_d import make_problem, make_world

    return make_problem(make_world(n, seed=seed), seed=seed)


def _afford(goal: str):
    def build(n: int, seed: int):
        from tests.planner.afford_toy import make_problem, make_scene

        return make_problem(make_scene(n, seed=seed), goal, seed=seed)

    return build


PROBLEMS = {"1-D blocker": _one_d, "afford mid-air": _afford("midair"), "afford holding": _afford("holding")}


def run(problem_builder, algorithm: str, n: int, reps: int, max_time: float) -> tuple[float, int]:
    times, solved = [], 0
    for seed in range(reps):
        problem = problem_builder(n, seed)
        t0 = time.monotonic()
        solution = solve(problem, algorithm, max_time=max_time)
        times.append(time.monotonic() - t0)
        solved += solution.stats.status is Status.SOLVED
    return statistics.median(times), solved


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--reps", type=int, default=3)
    parser.add_argument("--sizes", default="0,10,30,100")
    parser.add_argument("--max-time", type=float, default=15.0)
    parser.add_argument("--incremental-max", type=int, default=10)
    parser.add_argument("--problems", default=",".join(PROBLEMS))
    args = parser.parse_args(argv)
    sizes = [int(s) for s in args.sizes.split(",")]
    print(f"median planning time over {args.reps} seeds (solved/{args.reps}); max_time {args.max_time:g} s")
    print(f"{'problem':<16} {'extra':>5}  {'incremental':>16}  {'focused':>16}")
    for name in args.problems.split(","):
        builder = PROBLEMS[name]
        focused_at: dict[int, float] = {}
        for n in sizes:
            if n <= args.incremental_max:
                t, ok = run(builder, "incremental", n, args.reps, args.max_time)
                inc = f"{t:7.2f} s ({ok}/{args.reps})"
            else:
                inc = "not run (capped)"
            t, ok = run(builder, "focused", n, args.reps, args.max_time)
            focused_at[n] = t
            print(f"{name:<16} {n:>5}  {inc:>16}  {t:7.2f} s ({ok}/{args.reps})", flush=True)
        if sizes[0] in focused_at and sizes[-1] in focused_at and focused_at[sizes[0]] > 0:
            ratio = focused_at[sizes[-1]] / focused_at[sizes[0]]
            print(f"{name:<16} focused({sizes[-1]}) / focused({sizes[0]}) = {ratio:.2f}")
    print(f"incremental is not run above {args.incremental_max} extra objects: its stream instances "
          "and the facts it hands Fast Downward grow quadratically with them.")


if __name__ == "__main__":
    main()
