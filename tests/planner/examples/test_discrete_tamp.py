"""PDDLStream's discrete_tamp shape (action costs with a (:function ...) stream) ported to afford;
plans are replayed by the independent checker and their cost compared with a uniform-cost
search over every state of the problem."""

import numpy as np
import pytest

from afford.planner import Status
from tests.planner.examples.discrete_tamp.run import HERE, collision, distance, main
from tests.planner.replay import Replayer, cheapest_cost, key


def replayer(tamp) -> Replayer:
    candidates = {key(p) for p in list(tamp.poses) + list(tamp.initial.block_poses.values())}

    def oracle(pred, args):
        if pred == "pose":
            return key(args[0]) in candidates
        if pred == "conf":
            return True
        if pred == "kin":
            return key(args[0]) == key(args[1])  # GRASP is zero
        if pred == "cfree":
            return not collision(*args)
        raise AssertionError(pred)

    return Replayer((HERE / "domain.pddl").read_text(), oracle=oracle,
                    oracle_predicates=("pose", "conf", "kin", "cfree"), costs=lambda name, a: distance(*a))


def optimum(tamp) -> float:
    poses = [tuple(p) for p in list(tamp.initial.block_poses.values()) + list(tamp.poses)]
    start = (tuple(tamp.initial.conf), None, frozenset((b, tuple(p)) for b, p in tamp.initial.block_poses.items()))
    goal = {(b, tuple(p)) for b, p in tamp.goal_poses.items()}

    def successors(state):
        conf, held, placed = state
        for q in poses:
            if q != conf:
                yield distance(np.array(conf), np.array(q)), (q, held, placed)
        if held is None:
            for b, p in placed:
                if p == conf:
                    yield 1, (conf, b, placed - {(b, p)})
        elif conf in poses and all(p != conf for _, p in placed):
            yield 1, (conf, None, placed | {(held, conf)})

    return cheapest_cost(successors, start, lambda s: goal <= s[2])


@pytest.mark.parametrize("algorithm", ["incremental", "focused", "adaptive", "binding"])
def test_discrete_tamp_returns_the_cheapest_plan(algorithm):
    tamp, problem, plan, cost = main(["-a", algorithm, "-t", "120"])
    assert plan is not None
    replayed = replayer(tamp).replay(problem.init, plan, problem.goal)
    assert cost == replayed == optimum(tamp) == 14


def test_discrete_tamp_with_unit_costs_counts_steps():
    tamp, problem, plan, cost = main(["-a", "focused", "-u", "-t", "120"])
    assert plan is not None and cost == len(plan) == 8
    replayer(tamp).replay(problem.init, plan, problem.goal)


def test_a_function_returning_none_makes_its_action_unusable():
    from afford.planner import solve

    tamp, problem, _, _ = main(["-a", "focused", "-t", "60"])
    far = {"distance": lambda q1, q2: None if abs(q2[0] - q1[0]) > 1 or q1[1] != q2[1] else 1}
    blocked = problem.__class__(*list(problem)[:3], {**problem.stream_map, **far}, problem.init, problem.goal)
    solution = solve(blocked, "incremental", max_time=60, max_iterations=6)
    assert solution.plan is None and solution.stats.status is not Status.SOLVED
