"""The search is handed only the part of the domain that can apply to its facts."""

from __future__ import annotations

from afford.planner import PDDLProblem, Status, solve
from afford.planner.analysis import relevant_domain
from afford.planner.domain import parse_domain

DOMAIN = """
(define (domain rooms)
  (:requirements :strips :negative-preconditions :derived-predicates)
  (:predicates (at ?x) (link ?x ?y) (door ?d) (unlocked ?d) (key ?k) (haskey) (blocked ?x)
               (jammed ?x) (visited ?x))
  (:derived (blocked ?x) (and (jammed ?x) (at ?x)))
  (:action walk :parameters (?x ?y)
    :precondition (and (at ?x) (link ?x ?y) (not (blocked ?x)))
    :effect (and (at ?y) (visited ?y) (not (at ?x))))
  (:action take-key :parameters (?k)
    :precondition (key ?k)
    :effect (haskey))
  (:action unlock :parameters (?d)
    :precondition (and (door ?d) (haskey))
    :effect (unlocked ?d)))
"""


def test_actions_and_axioms_needing_predicates_without_facts_are_left_out():
    domain = parse_domain(DOMAIN)
    pruned = relevant_domain(domain, frozenset({"at", "link"}))
    assert set(pruned.actions) == {"walk"}  # no key: no haskey; no door: no unlock
    assert pruned.axioms == {}  # nothing is ever jammed
    text = repr(pruned.actions["walk"].precondition)
    assert "blocked" not in text and "link" in text  # (not (blocked ?x)) is true, so left out


def test_an_action_stays_when_another_kept_action_adds_what_it_needs():
    domain = parse_domain(DOMAIN)
    pruned = relevant_domain(domain, frozenset({"at", "link", "key", "door", "jammed"}))
    assert set(pruned.actions) == {"walk", "take-key", "unlock"}
    assert set(pruned.axioms) == {"blocked"}


def test_kept_predicates_count_as_present():
    domain = parse_domain(DOMAIN)
    pruned = relevant_domain(domain, frozenset({"door"}), keep=frozenset({"haskey"}))
    assert "unlock" in pruned.actions


def _replay(plan, init: set, goal: tuple) -> bool:
    state = set(init)
    for action in plan:
        x, y = action.args
        if ("at", x) not in state or ("link", x, y) not in state or ("jammed", x) in state:
            return False
        state = (state - {("at", x)}) | {("at", y), ("visited", y)}
    return goal in state


def test_a_problem_without_keys_or_doors_is_still_solved_with_a_valid_plan():
    init = {("at", "a"), ("link", "a", "b"), ("link", "b", "c"), ("link", "c", "d")}
    problem = PDDLProblem(DOMAIN, {}, None, {}, sorted(init), ("visited", "d"))
    solution = solve(problem, "incremental", max_time=60)
    assert solution.stats.status is Status.SOLVED
    assert [a.name for a in solution.plan] == ["walk"] * 3
    assert _replay(solution.plan, init, ("visited", "d"))


def test_a_jammed_room_still_blocks_the_way_after_pruning():
    init = {("at", "a"), ("link", "a", "b"), ("jammed", "a")}
    problem = PDDLProblem(DOMAIN, {}, None, {}, sorted(init), ("visited", "b"))
    solution = solve(problem, "incremental", max_time=60)
    assert solution.stats.status is not Status.SOLVED


def test_a_fact_view_hides_the_fluents_without_copying_and_sees_later_facts():
    from afford.planner.evaluate import FactIndex, FactView
    from afford.planner.logic import Fact

    index = FactIndex([Fact("link", ("a", "b")), Fact("at", ("a",))])
    view = FactView(index, frozenset({"at"}))
    assert Fact("link", ("a", "b")) in view and Fact("at", ("a",)) not in view
    assert list(view.match("at", (None,))) == []
    index.add(Fact("link", ("b", "c")))  # a fact added later (a test result) is seen at once
    assert list(view.match("link", ("b", None))) == [("b", "c")]
    assert set(view) == {Fact("link", ("a", "b")), Fact("link", ("b", "c"))}


def test_solve_hands_the_search_only_the_actions_its_facts_can_use():
    """solve() always sets a search compiler (costs, skeletons); without skeletons the domain
    each search gets is still the pruned one (it was the whole domain once a compiler was set)."""
    from afford.planner.backend import FastDownward

    seen: list[str] = []

    class Recording:
        def search(self, domain_pddl, problem_pddl, *, time_limit):
            seen.append(domain_pddl)
            return FastDownward().search(domain_pddl, problem_pddl, time_limit=time_limit)

    init = {("at", "a"), ("link", "a", "b"), ("link", "b", "c")}
    problem = PDDLProblem(DOMAIN, {}, None, {}, sorted(init), ("visited", "c"))
    solution = solve(problem, "incremental", max_time=60, backend=Recording())
    assert solution.stats.status is Status.SOLVED
    assert _replay(solution.plan, init, ("visited", "c"))
    assert seen and all("(:action walk" in d and "(:action take-key" not in d and "(:action unlock" not in d
                    for d in seen)
