import pytest

from afford.planner import Status, solve
from tests.planner.afford_toy import check_plan, make_problem, make_scene


@pytest.mark.parametrize("algorithm", ["incremental", "focused"])
@pytest.mark.parametrize("goal", ["holding", "midair"])
def test_afford_toy_is_solved_and_replays(algorithm, goal):
    scene = make_scene(0)
    problem = make_problem(scene, goal)
    solution = solve(problem, algorithm, max_time=60)
    assert solution.stats.status is Status.SOLVED, solution.stats.message
    check_plan(scene, problem, solution.plan)
