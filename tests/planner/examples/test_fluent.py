"""PDDLStream's fluent shape: afford supports streams with :fluents, and names the fluent tests it does not."""

import pytest

from afford.planner import StreamDefinitionError
from tests.planner.examples.fluent.run import WITHOUT_FLUENT_TEST, main


def test_a_test_with_fluents_is_refused_by_name():
    with pytest.raises(StreamDefinitionError, match="tests with :fluents are not supported"):
        main()


def test_a_fluent_stream_is_called_in_the_state_of_its_step():
    solution = main(WITHOUT_FLUENT_TEST, goal=("Holding", "b2"))
    (step,) = solution.plan
    assert step.name == "pick" and step.args == ("b2", [0, 1])


@pytest.mark.xfail(strict=True, reason=(
    "known bug: focused disables the failed fluent instance by (stream, inputs), not by state, "
    "so it re-plans the one-step pick of b1 forever instead of picking b2 first"))
def test_a_fluent_stream_that_fails_in_the_initial_state_succeeds_after_the_state_changes():
    from afford.planner import solve
    from tests.planner.examples.fluent.run import problem

    solution = solve(problem(WITHOUT_FLUENT_TEST, ("Holding", "b1")), "focused", max_time=5)
    assert [(a.name, a.args[0]) for a in solution.plan] == [("pick", "b2"), ("pick", "b1")]
