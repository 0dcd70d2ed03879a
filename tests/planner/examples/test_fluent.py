"""PDDLStream's fluent shape: a stream and a test that see the state's facts (``:fluents``),
called in the state of the plan step that needs them; plans replayed by the independent checker."""

import pytest

from afford.planner import Status, from_test, solve
from tests.planner.examples.fluent.run import DOMAIN_PDDL, WITHOUT_FLUENT_TEST, main, problem
from tests.planner.replay import Replayer

ALGORITHMS = ["incremental", "focused", "adaptive", "binding"]


def replay(p, plan, cleanable=lambda o: True) -> None:
    def oracle(pred, args):
        if pred == "feasible":
            return list(args[1]) == [0, 1]
        return cleanable(args[0])

    Replayer(DOMAIN_PDDL, oracle=oracle, oracle_predicates=("feasible", "cleanable")).replay(p.init, plan, p.goal)


def test_pddlstreams_fluent_example_cleans_cooks_and_cleans_again():
    solution = main()
    assert [(a.name, a.args) for a in solution.plan] == [("clean", ("b1",)), ("cook", ("b1",)), ("clean", ("b1",))]
    replay(problem(), solution.plan)


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_a_fluent_test_is_called_with_the_state_of_each_step_that_needs_it(algorithm):
    p = problem()
    seen = []

    def cleanable(o, fluents=()):
        seen.append(frozenset(fluents))
        return True

    p.stream_map["test-cleanable"] = from_test(cleanable)
    solution = solve(p, algorithm, max_time=60)
    assert solution.stats.status is Status.SOLVED
    replay(p, solution.plan)
    assert frozenset({("cooked", "b1")}) in seen  # the second clean, after the cook (as PDDLStream: lower case)


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_no_plan_uses_a_fluent_test_in_a_state_where_it_fails(algorithm):
    """Cleanable only while nothing is cooked: clean, cook, clean is not a plan (the test passed
    in the initial state, so its fact is real, but the second clean's state fails it)."""
    p = problem()
    p.stream_map["test-cleanable"] = from_test(lambda o, fluents=(): not fluents)
    solution = solve(p, algorithm, max_time=60, max_search_calls=12)
    assert solution.plan is None
    assert solution.stats.status is Status.BUDGET_EXHAUSTED


def test_a_fluent_stream_is_called_in_the_state_of_its_step():
    solution = main(WITHOUT_FLUENT_TEST, goal=("Holding", "b2"))
    (step,) = solution.plan
    assert step.name == "pick" and step.args == ("b2", [0, 1])


def test_a_fluent_stream_that_fails_in_the_initial_state_succeeds_after_the_state_changes():
    solution = solve(problem(WITHOUT_FLUENT_TEST, ("Holding", "b1")), "focused", max_time=5)
    assert [(a.name, a.args[0]) for a in solution.plan] == [("pick", "b2"), ("pick", "b1")]
    replay(problem(WITHOUT_FLUENT_TEST, ("Holding", "b1")), solution.plan)


@pytest.mark.parametrize("option", ["state_disabling", "results_in_state"])
def test_without_state_disabling_or_results_in_state_the_fluent_pick_is_not_found(monkeypatch, option):
    """Each half is needed: disabled everywhere (before), the pick of b1 is re-planned in the
    initial state after every re-enabling; without the check of the state a fluent result
    was made in, the optimal search afterwards takes b1's pick made after b2's for a
    one-step plan from the initial state."""
    from afford.planner.algorithms import Focused

    monkeypatch.setattr(Focused, option, False)
    solution = solve(problem(WITHOUT_FLUENT_TEST, ("Holding", "b1")), "focused", max_time=5, max_search_calls=12)
    assert solution.plan is None or [(a.name, a.args[0]) for a in solution.plan] != [("pick", "b2"), ("pick", "b1")]
