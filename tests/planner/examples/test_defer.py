"""PDDLStream's advanced/defer shape ported to afford: a motion stream PDDLStream would defer,
an empty region test, a constant sampler and a derived goal; plans replayed by the independent
checker. afford accepts ``defer_fn`` and ``replan_actions`` and ignores them (documented in
afford.planner.compat): its optimistic algorithms call a stream only for the plan that needs it."""

import numpy as np
import pytest

from afford.planner import Status
from tests.planner.examples.defer.run import ABOVE, CRATE_POSE, DOMAIN_PDDL, SHELF_POSE, main
from tests.planner.replay import Replayer, key

ALGORITHMS = ["incremental", "focused", "adaptive", "binding"]
OPTIMISTIC = ["focused", "adaptive", "binding"]


def replay(problem, plan) -> float:
    poses = {key(SHELF_POSE), key(CRATE_POSE)}

    def oracle(pred, args):
        if pred == "conf":
            return True
        if pred == "pose":
            return key(args[0]) in poses
        if pred == "contain":
            return key(args[0]) == key(SHELF_POSE) and args[1] == "shelf"
        if pred == "kin":
            return key(args[0]) == key(np.asarray(args[1]) + ABOVE)
        if pred == "motion":
            q1, t, q2 = args
            return key(list(t)) == key([q1, q2])
        raise AssertionError(pred)

    return Replayer(DOMAIN_PDDL, oracle=oracle, oracle_predicates=("conf", "pose", "contain", "kin", "motion")
                    ).replay(problem.init, plan, problem.goal)  # fmt: skip


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_the_crate_ends_on_the_shelf_at_the_sampled_pose(algorithm):
    problem, solution = main(["-a", algorithm, "-t", "120"])
    assert solution.stats.status is Status.SOLVED
    replay(problem, solution.plan)
    (place,) = [a for a in solution.plan if a.name == "place"]
    assert key(place.args[1]) == key(SHELF_POSE)


def test_incremental_finds_the_four_step_plan():
    problem, solution = main(["-a", "incremental", "-t", "120"])
    assert [a.name for a in solution.plan] == ["move", "pick", "move", "place"]


@pytest.mark.parametrize("algorithm", OPTIMISTIC)
def test_optimistic_algorithms_find_the_four_step_plan(algorithm):
    """The greedy search goes start -> above the shelf -> above the crate (two moves back to back);
    the optimal search over the sampled values and one optimistic layer finds the direct move."""
    problem, solution = main(["-a", algorithm, "-t", "120"])
    assert [a.name for a in solution.plan] == ["move", "pick", "move", "place"]
    replay(problem, solution.plan)


@pytest.mark.parametrize("algorithm", OPTIMISTIC)
def test_optimistic_algorithms_call_the_motion_stream_only_for_moves_their_plans_make(algorithm):
    """Each pair at most once, the final plan's moves among them, and at most the greedy plan's
    three moves and the direct one: fewer than incremental, which calls every pair it grounds."""
    motions: list = []
    problem, solution = main(["-a", algorithm, "-t", "120"], motions=motions)
    moves = {(key(tuple(a.args[0])), key(tuple(a.args[2]))) for a in solution.plan if a.name == "move"}
    called = [(key(q1), key(q2)) for q1, q2 in motions]
    assert len(set(called)) == len(called)
    assert moves <= set(called)
    assert len(called) <= 4


def test_incremental_calls_the_motion_stream_on_every_pair_it_grounds():
    motions: list = []
    main(["-a", "incremental", "-t", "120"], motions=motions)
    assert len(motions) > 4
