"""PDDLStream's counting shape: a chain of stream calls, no action but the last. ``achieve``'s
?x is mentioned only by the test predicate Large: the focused algorithms' relaxed reachability
binds it through its type (algorithms.assume_tests), and the placeholder it names is made even
though no fact of the plan's support mentions it."""

import pytest

from afford.planner import Status
from tests.planner.examples.counting.run import DOMAIN_PDDL, main
from tests.planner.replay import Replayer


@pytest.mark.parametrize("algorithm", ["incremental", "focused", "adaptive", "binding"])
def test_counting_reaches_a_large_integer(algorithm):
    problem, solution = main(["-a", algorithm, "-t", "120"], n=5)
    assert solution.stats.status is Status.SOLVED
    (step,) = solution.plan
    assert step.name == "achieve" and step.args[0] >= 5
    Replayer(DOMAIN_PDDL, oracle=lambda pred, args: pred == "large" and args[0] >= 5,
             oracle_predicates=("large",)).replay(problem.init, solution.plan, problem.goal)
    assert solution.stats.streams["increment"].calls >= 5
