"""Per-state disabling of a failed ``:fluents`` stream (afford.planner.guards, Focused.state_disabling)."""

import pytest

from afford.planner import Status, solve
from afford.planner.algorithms import Focused
from afford.planner.analysis import relevant_domain
from afford.planner.guards import blocked_predicate, guard_initial_state, unchanged_predicate
from afford.planner.problem import compile_problem
from afford.planner.writer import domain_text
from tests.planner.examples.fluent.run import WITHOUT_FLUENT_TEST, problem


def _tasks():
    task = compile_problem(problem(WITHOUT_FLUENT_TEST, ("Holding", "b1")))
    return task, guard_initial_state(task)


def test_the_unchanged_flag_is_deleted_by_the_actions_that_change_the_streams_fluents_only():
    _, guarded = _tasks()
    flag = unchanged_predicate("sample-feasible")
    deleting = {name for name, act in guarded.domain.actions.items() if any(a.predicate == flag for a in act.delete)}
    assert deleting == {"pick"}  # pick deletes OnTable; clean and cook touch no fluent of the stream


def test_an_action_needing_a_fluent_result_is_guarded_in_the_initial_state():
    task, guarded = _tasks()
    pick = guarded.domain.actions["pick"]
    text = str(pick.precondition)
    assert blocked_predicate("feasible") in text
    assert "fails-at-init" not in str(task.domain.actions["pick"].precondition)


def test_without_failures_the_search_domain_is_printed_as_before():
    """No fails-at-init fact: the guards and the flag fold away (relevant_domain), and the text
    handed to Fast Downward is the one of the unguarded domain."""
    task, guarded = _tasks()
    present = frozenset(f.predicate for f in task.init) | {"feasible"}
    before = domain_text(relevant_domain(task.domain, present, task.test_predicates), task.test_predicates)
    after = domain_text(relevant_domain(guarded.domain, present, task.test_predicates), task.test_predicates)
    assert after == before


def test_a_failure_at_init_keeps_the_result_usable_after_the_state_changes():
    """The search sees the guard: b1's pick, disabled when it gave nothing at init, is re-enabled
    for the states after a pick (the fails-at-init fact and the flag), so the one-step pick of
    b1 is no plan, the pick after b2's is: 5 searches (the one-step plan, none with b1's pick
    disabled, the two-step plan, and two of the optimal search afterwards, whose one-step plans
    use b1's pick outside the state it was made in)."""
    solution = solve(problem(WITHOUT_FLUENT_TEST, ("Holding", "b1")), "focused", max_time=5)
    assert solution.stats.status is Status.SOLVED
    assert solution.stats.search_calls <= 5


def _task2(method: str, seed: int):
    pytest.importorskip("pybullet")
    from afford.benchmarks.planner import task_problem

    return task_problem(2, 20, seed, method, None)


@pytest.mark.parametrize("option", ["state_disabling", "state_family"])
def test_task2_walks_to_the_targets_pick_positions_are_not_proposed_again_at_init(monkeypatch, option):
    """Task 2 (hand, seed 64, 20 extra objects): the walk from the start to a pick position of
    the target fails in the initial state (the blocker); disabled there only (and, with
    ``state_family``, for the target's other pick positions too) it is not proposed again
    after the re-enablings: 7 searches instead of 8 with either option off, the same 6-step plan
    shape."""
    runs = {}
    for on in (True, False):
        monkeypatch.setattr(Focused, option, on)
        solution = solve(_task2("hand", 64), "focused", max_time=60)
        assert solution.stats.status is Status.SOLVED
        assert [a.name for a in solution.plan] == ["move", "pick", "move", "drop", "move", "pick"]
        runs[on] = solution.stats.search_calls
    assert runs[True] < runs[False]


def test_guard_at_once_guards_the_failed_pick_without_disabling_it_first(monkeypatch):
    """The first version of state disabling (kept as an option): b1's pick is guarded at init as
    soon as it gives nothing, so no search is spent with it disabled: 4 searches instead of 5."""
    monkeypatch.setattr(Focused, "guard_at_once", True)
    solution = solve(problem(WITHOUT_FLUENT_TEST, ("Holding", "b1")), "focused", max_time=5)
    assert [(a.name, a.args[0]) for a in solution.plan] == [("pick", "b2"), ("pick", "b1")]
    assert solution.stats.search_calls == 4
