"""PDDLStream's counting shape: a chain of stream calls, no action but the last."""

import pytest

from afford.planner import Status
from tests.planner.examples.counting.run import DOMAIN_PDDL, main
from tests.planner.replay import Replayer

OPTIMISTIC_BUG = pytest.mark.xfail(strict=True, reason=(
    "known bug: the focused algorithms' relaxed reachability check (algorithms.py) cannot bind "
    "achieve's ?x, which only the test predicate Large mentions, so it raises the level forever"))


@pytest.mark.parametrize("algorithm", [
    "incremental",
    pytest.param("focused", marks=OPTIMISTIC_BUG),
    pytest.param("adaptive", marks=OPTIMISTIC_BUG),
    pytest.param("binding", marks=OPTIMISTIC_BUG),
])  # fmt: skip
def test_counting_reaches_a_large_integer(algorithm):
    problem, solution = main(["-a", algorithm, "-t", "120" if algorithm == "incremental" else "3"], n=5)
    assert solution.stats.status is Status.SOLVED
    (step,) = solution.plan
    assert step.name == "achieve" and step.args[0] >= 5
    Replayer(DOMAIN_PDDL, oracle=lambda pred, args: pred == "large" and args[0] >= 5,
             oracle_predicates=("large",)).replay(problem.init, solution.plan, problem.goal)
    assert solution.stats.streams["increment"].calls >= 5
