import time

import pytest

from afford.benchmarks.toys.one_d import check_plan, make_problem, make_world
from afford.planner import Status, solve


@pytest.mark.parametrize("algorithm", ["incremental", "focused"])
def test_blocker_is_moved_out_of_the_narrow_region_first(algorithm):
    world = make_world()
    solution = solve(make_problem(world), algorithm, max_time=60)
    assert solution.stats.status is Status.SOLVED
    assert len(solution.plan) >= 8
    picked = [a.args[0] for a in solution.plan if a.name == "pick"]
    assert "blocker" in picked and picked[-1] == "target"
    check_plan(world, solution.plan)


def test_focused_ignores_many_irrelevant_blocks():
    world = make_world(60)
    t0 = time.monotonic()
    solution = solve(make_problem(world), "focused", max_time=60)
    assert solution.stats.status is Status.SOLVED
    check_plan(world, solution.plan)
    assert time.monotonic() - t0 < 10


def test_incremental_solves_with_some_irrelevant_blocks():
    world = make_world(5)
    solution = solve(make_problem(world), "incremental", max_time=60)
    assert solution.stats.status is Status.SOLVED
    check_plan(world, solution.plan)


@pytest.mark.parametrize("algorithm", ["incremental", "focused"])
def test_same_seed_gives_same_plan(algorithm):
    plans = []
    for _ in range(2):
        world = make_world(3)
        solution = solve(make_problem(world, seed=7), algorithm, max_time=60)
        plans.append([(a.name, tuple(float(x[0]) if hasattr(x, "shape") else x for x in a.args))
                      for a in solution.plan])  # fmt: skip
    assert plans[0] == plans[1]


@pytest.mark.parametrize("algorithm", ["incremental", "focused"])
def test_max_time_is_honoured_when_a_sampler_never_succeeds(algorithm):
    world = make_world()
    t0 = time.monotonic()
    solution = solve(make_problem(world, sampler_fails=True), algorithm, max_time=2.0)
    elapsed = time.monotonic() - t0
    assert solution.plan is None
    assert solution.stats.status is Status.TIMEOUT
    assert elapsed < 2.0 + 1.5
