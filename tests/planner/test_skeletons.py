"""Skeleton constraints and max_cost (PDDLStream's PlanConstraints) are honoured."""

import pytest

from afford.benchmarks.toys.one_d import check_plan, make_problem, make_world
from afford.planner import WILD, PlanConstraints, PlannerError, Status, solve
from tests.planner.examples.discrete_tamp.run import main

# the 8-step plan, with the blocker's pick and place tied by the same configuration variable
SKELETON = [
    ("move", [WILD, "?q1"]),
    ("pick", ["blocker", WILD, "?q1"]),
    ("move", ["?q1", "?q2"]),
    ("place", ["blocker", WILD, "?q2"]),
    ("move", ["?q2", "?q3"]),
    ("pick", ["target", WILD, "?q3"]),
    ("move", ["?q3", "?q4"]),
    ("place", ["target", WILD, "?q4"]),
]


@pytest.mark.parametrize("algorithm", ["incremental", "focused", "adaptive"])
def test_an_exact_skeleton_is_followed(algorithm):
    world = make_world()
    solution = solve(make_problem(world), algorithm, max_time=120,
                     constraints=PlanConstraints(skeletons=[SKELETON], exact=True))  # fmt: skip
    assert solution.stats.status is Status.SOLVED
    check_plan(world, solution.plan)
    assert [a.name for a in solution.plan] == [name for name, _ in SKELETON]
    assert solution.plan[1].args[0] == "blocker" and solution.plan[5].args[0] == "target"
    assert solution.plan[0].args[1] == solution.plan[1].args[2] == solution.plan[2].args[0]


def test_a_skeleton_that_cannot_reach_the_goal_gives_no_plan():
    world = make_world()
    skeleton = [("move", [WILD, "?q"]), ("pick", ["target", WILD, "?q"]), ("move", ["?q", "?q2"]),
                ("place", ["target", WILD, "?q2"])]  # the blocker still fills the goal region
    solution = solve(make_problem(world), "incremental", max_time=60, max_iterations=4,
                     constraints=PlanConstraints(skeletons=[skeleton]))  # fmt: skip
    assert solution.plan is None


def test_a_skeleton_naming_an_unknown_action_is_an_error():
    with pytest.raises(PlannerError, match="unknown action 'fly'"):
        solve(make_problem(make_world()), constraints=PlanConstraints(skeletons=[[("fly", [WILD])]]))


@pytest.mark.parametrize("max_cost, solved", [(13, False), (14, True)])
def test_max_cost_bounds_the_plan_cost(max_cost, solved, monkeypatch):
    import tests.planner.examples.discrete_tamp.run as run

    original = run.solve
    monkeypatch.setattr(run, "solve", lambda problem, **kw: original(
        problem, constraints=PlanConstraints(max_cost=max_cost), max_iterations=6, **kw))
    _, _, plan, cost = main(["-a", "incremental", "-t", "60"])
    assert (plan is not None) is solved
    if solved:
        assert cost == 14
