"""PDDLStream's blocksworld shape: plain PDDL, length-optimal plans checked against breadth-first search."""

import pytest

from tests.planner.examples.blocksworld.run import (
    DOMAIN_PDDL,
    GOAL,
    INIT,
    main_pddl,
    main_pddlstream,
)
from tests.planner.replay import Replayer, cheapest_cost


def _optimal_length() -> float:
    blocks = "abcd"

    def successors(state):
        on, held = state  # on: frozenset of (block, below or "table"); held: block or None
        tops = {b for b in blocks if b != held and all(below != b for _, below in on)}
        if held is None:
            for b, below in on:
                if b in tops:
                    yield 1, (on - {(b, below)}, b)
        else:
            yield 1, (on | {(held, "table")}, None)
            for t in tops:
                if any(b == t for b, _ in on):
                    yield 1, (on | {(held, t)}, None)

    start = (frozenset({("a", "table"), ("b", "a"), ("c", "b"), ("d", "table")}), None)
    goal = {("a", "b"), ("b", "c"), ("c", "d")}
    return cheapest_cost(successors, start, lambda s: goal <= s[0] and s[1] is None)


def test_solve_from_pddl_gives_a_shortest_plan():
    plan, cost = main_pddl()
    assert cost == Replayer(DOMAIN_PDDL).replay(INIT, plan, GOAL) == len(plan) == _optimal_length()


@pytest.mark.parametrize("algorithm", ["incremental", "focused", "adaptive", "binding"])
def test_every_algorithm_gives_a_shortest_plan_without_streams(algorithm):
    solution = main_pddlstream(algorithm)
    assert Replayer(DOMAIN_PDDL).replay(INIT, solution.plan, GOAL) == len(solution.plan) == _optimal_length()
