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
@pytest.mark.xfail(strict=True, reason=(
    "known bug (focused algorithms, afford/planner/algorithms.py + optimize.py): the plan has two moves "
    "back to back (start -> above the shelf -> above the crate), 5 steps where 4 do: the polishing A* "
    "only sees the motions already sampled, and the motion start -> above the crate never was"))
def test_optimistic_algorithms_find_the_four_step_plan(algorithm):
    problem, solution = main(["-a", algorithm, "-t", "120"])
    assert [a.name for a in solution.plan] == ["move", "pick", "move", "place"]


@pytest.mark.parametrize("algorithm", OPTIMISTIC)
def test_optimistic_algorithms_call_the_motion_stream_only_for_the_plans_moves(algorithm):
    motions: list = []
    problem, solution = main(["-a", algorithm, "-t", "120"], motions=motions)
    moves = {(key(tuple(a.args[0])), key(tuple(a.args[2]))) for a in solution.plan if a.name == "move"}
    assert {(key(q1), key(q2)) for q1, q2 in motions} == moves


def test_incremental_calls_the_motion_stream_on_every_pair_it_grounds():
    motions: list = []
    main(["-a", "incremental", "-t", "120"], motions=motions)
    assert len(motions) > 4
