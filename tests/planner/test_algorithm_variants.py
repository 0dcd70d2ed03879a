"""The adaptive and binding algorithms solve the toy problems (plans replayed by the toys' checkers)."""

import pytest

from afford.benchmarks.toys.afford_toy import check_plan as check_toy
from afford.benchmarks.toys.afford_toy import make_problem as make_toy
from afford.benchmarks.toys.afford_toy import make_scene
from afford.benchmarks.toys.one_d import check_plan, make_problem, make_world
from afford.planner import Status, solve, solve_adaptive, solve_binding


@pytest.mark.parametrize("entry", [solve_adaptive, solve_binding])
def test_variants_solve_the_line_world_with_irrelevant_blocks(entry):
    world = make_world(10)
    solution = entry(make_problem(world), max_time=120)
    assert solution.stats.status is Status.SOLVED
    check_plan(world, solution.plan)


@pytest.mark.parametrize("algorithm", ["adaptive", "binding"])
def test_variants_solve_the_afford_toy(algorithm):
    scene = make_scene(0)
    problem = make_toy(scene, "holding")
    solution = solve(problem, algorithm, max_time=120)
    assert solution.stats.status is Status.SOLVED
    check_toy(scene, problem, solution.plan)


@pytest.mark.parametrize("algorithm", ["adaptive", "binding"])
def test_variants_are_deterministic(algorithm):
    plans = [[(a.name, repr(a.args)) for a in solve(make_problem(make_world(), seed=3), algorithm,
                                                     max_time=120).plan] for _ in range(2)]  # fmt: skip
    assert plans[0] == plans[1]
