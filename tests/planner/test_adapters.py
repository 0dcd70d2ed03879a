import numpy as np
import pytest

from afford.benchmarks.toys.one_d import DOMAIN, STREAMS, check_plan, make_problem, make_world
from afford.planner import PDDLProblem, Status, from_list_fn, from_sampler, solve


def _with(stream_map_changes, goal=None):
    world = make_world()
    base = make_problem(world)
    stream_map = {**base.stream_map, **stream_map_changes}
    problem = PDDLProblem(DOMAIN, {}, STREAMS, stream_map, base.init, goal or base.goal)
    return world, problem


@pytest.mark.parametrize("algorithm", ["incremental", "focused"])
def test_sampler_and_list_fn_adapters_drive_the_planner(algorithm):
    rng = np.random.default_rng(0)
    world = make_world()
    regions = world.regions

    def sampler(b, r):
        lo, hi = regions[r]
        return (float(rng.uniform(lo + 0.25, hi - 0.25)),)

    world, problem = _with({
        "sample-pose": from_sampler(sampler),
        "inverse-kinematics": from_list_fn(lambda b, p: [(float(np.round(p, 9)),)]),
    })  # fmt: skip
    solution = solve(problem, algorithm, max_time=60)
    assert solution.stats.status is Status.SOLVED
    check_plan(world, solution.plan)


def test_goal_with_exists_and_not():
    goal = ("and", ("exists", ("?p",), ("AtPose", "target", "?p")), ("not", ("HandEmpty",)))
    _, problem = _with({}, goal)
    solution = solve(problem, "focused", max_time=60)
    assert solution.stats.status is Status.SOLVED
    assert solution.plan[-1].name == "pick"
