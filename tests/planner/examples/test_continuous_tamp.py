"""PDDLStream's continuous_tamp shape (2 blocks into a goal region; costs; a forall/imply place
precondition), ported to afford; plans replayed by the independent checker with numpy geometry."""

import numpy as np
import pytest

from afford.planner import Status
from tests.planner.examples.continuous_tamp.run import (
    GRASP,
    HERE,
    collision_free,
    contained,
    distance,
    main,
)
from tests.planner.replay import Replayer, key


def replayer(tamp) -> Replayer:
    def oracle(pred, args):
        blocks, arrays = set(tamp.block_poses), [a for a in args if isinstance(a, np.ndarray)]
        wanted = {"kin": 2, "cfree": 2, "contained": 1}.get(pred)
        if wanted is not None and not (isinstance(args[0], str) and args[0] in blocks and len(arrays) == wanted):
            return False  # quantifiers range over every value: only block, pose (, ...) tuples count
        if pred == "pose":
            return True
        if pred == "conf" or pred == "traj" or pred == "region":
            return True
        if pred == "kin":
            b, q, p = args
            return key(q) == key(np.asarray(p) + GRASP)
        if pred == "motion":
            q1, t, q2 = args
            return key(t) == key((tuple(q1), tuple(q2)))
        if pred == "cfree":
            return args[2] in blocks and collision_free(*args)
        if pred == "contained":
            b, p, r = args
            return r in tamp.regions and contained(tamp.regions[r], p)
        raise AssertionError(pred)

    return Replayer((HERE / "domain.pddl").read_text(), oracle=oracle, costs=lambda name, a: distance(*a),
                    oracle_predicates=("pose", "conf", "traj", "kin", "motion", "cfree", "contained"))  # fmt: skip


@pytest.mark.parametrize("algorithm", ["focused", "adaptive"])
def test_two_blocks_are_placed_in_the_red_region(algorithm):
    tamp, problem, solution = main(["-a", algorithm, "-t", "120"])
    assert solution.stats.status is Status.SOLVED, solution.stats.message
    cost = replayer(tamp).replay(problem.init, solution.plan, problem.goal)
    assert solution.cost == pytest.approx(cost)
    names = [a.name for a in solution.plan]
    assert names.count("pick") == names.count("place") == 2 and len(names) == 8
