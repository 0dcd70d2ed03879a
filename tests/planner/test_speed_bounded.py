"""A bounded optimal search that can find nothing is answered in Python, with the same plan."""

from __future__ import annotations

import pytest

from afford.benchmarks.toys.one_d import check_plan, make_problem, make_world
from afford.planner import Status, solve
from afford.planner.backend import FastDownward
from afford.planner.bounded import plan_within
from afford.planner.domain import parse_domain
from afford.planner.engine import Engine
from afford.planner.logic import Atom, Fact
from tests.planner.test_speed_translate import DOMAIN as ROOMS_TEXT

ROOMS = parse_domain(ROOMS_TEXT)  # walk between rooms; at a jammed room the walk out is blocked



def _rooms(*jammed: str) -> tuple[list[Fact], dict[str, str]]:
    rooms = "abcd"
    init = [Fact("at", ("a",))] + [Fact("link", (x, y)) for x, y in zip(rooms, rooms[1:], strict=False)]
    init += [Fact("link", ("a", "c"))] + [Fact("jammed", (r,)) for r in jammed]
    return init, dict.fromkeys(rooms, "object")


def test_a_plan_is_found_at_its_length_and_not_below():
    init, objects = _rooms()
    goal = Atom("visited", ("d",))
    assert plan_within(ROOMS, init, goal, objects, 1) is False
    assert plan_within(ROOMS, init, goal, objects, 2) is True  # a -> c -> d


def test_a_derived_negative_precondition_is_evaluated_in_each_state():
    init, objects = _rooms("c")  # at c the walk out is blocked: d is never reached
    assert plan_within(ROOMS, init, Atom("visited", ("d",)), objects, 6) is False
    assert plan_within(ROOMS, init, Atom("visited", ("c",)), objects, 6) is True


def test_the_search_gives_up_after_its_state_budget():
    init, objects = _rooms()
    assert plan_within(ROOMS, init, Atom("visited", ("z",)), objects, 6, max_states=2) is None
    assert plan_within(ROOMS, init, Atom("visited", ("d",)), objects, 6, max_steps=5) is None  # too deep


def _counting(monkeypatch) -> list[int | None]:
    bounds: list[int | None] = []
    original = FastDownward.search

    def search(self, *args, **kwargs):
        bounds.append(self.cost_bound)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(FastDownward, "search", search)
    return bounds


def _solve_rooms(monkeypatch, prove: bool):
    from afford.planner import PDDLProblem

    init, _ = _rooms()
    monkeypatch.setattr(Engine, "prove", prove)
    facts = [(f.predicate, *f.args) for f in init]
    return solve(PDDLProblem(ROOMS_TEXT, {}, None, {}, facts, ("visited", "d")), "focused", max_time=60)


def test_the_optimal_check_after_a_plan_needs_no_search_call_and_keeps_the_plan(monkeypatch):
    bounds = _counting(monkeypatch)
    before = _solve_rooms(monkeypatch, prove=False)
    searched = list(bounds)
    assert any(b is not None for b in searched)  # the bounded optimal search was made
    bounds.clear()
    after = _solve_rooms(monkeypatch, prove=True)
    assert after.stats.status is before.stats.status is Status.SOLVED
    assert [(a.name, a.args) for a in after.plan] == [(a.name, a.args) for a in before.plan]
    assert len(after.plan) == 2  # a -> c -> d
    assert after.stats.search_calls == before.stats.search_calls  # a proof counts as a search
    assert bounds == [b for b in searched if b is None]  # the bounded one was not made


@pytest.mark.parametrize("seed", [0, 1])
def test_a_proof_that_gives_up_leaves_the_plan_to_the_search(monkeypatch, seed):
    world = make_world()
    plans = []
    for prove in (False, True):
        monkeypatch.setattr(Engine, "prove", prove)
        solution = solve(make_problem(world, seed=seed), "focused", max_time=60)
        assert solution.stats.status is Status.SOLVED
        check_plan(world, solution.plan)
        plans.append(([(a.name, a.args) for a in solution.plan], solution.stats.search_calls))
    assert plans[0] == plans[1]


def _many_links(n: int) -> tuple[list[Fact], dict[str, str]]:
    rooms = [f"r{i}" for i in range(n)]
    init = [Fact("at", ("r0",))] + [Fact("link", (x, y)) for x in rooms for y in rooms if x != y]
    return init, dict.fromkeys(rooms, "object")


def test_the_states_fluent_facts_lead_each_join_and_the_answers_stay(monkeypatch):
    """The walk's ``(at ?x)`` is joined before the static ``(link ?x ?y)`` written before it:
    each state's join looks at the links out of one room, not at all of them, and every answer
    is as with the domain's own order."""
    from afford.planner import bounded
    from afford.planner.evaluate import FactIndex

    rows = []
    original = FactIndex.match

    def counting(self, predicate, pattern):
        found = original(self, predicate, pattern)
        rows.append(len(found))
        return found

    monkeypatch.setattr(FactIndex, "match", counting)
    text = ROOMS_TEXT.replace("(and (at ?x) (link ?x ?y)", "(and (link ?x ?y) (at ?x)")
    assert text != ROOMS_TEXT
    domain = parse_domain(text)
    init, objects = _many_links(6)
    cases = [(Atom("visited", ("r5",)), k) for k in (0, 1, 2)] + [(Atom("visited", ("zz",)), 2)]
    lean = [plan_within(domain, init, goal, objects, k) for goal, k in cases]
    lean_rows = sum(rows)
    rows.clear()
    monkeypatch.setattr(bounded, "_fluents_first", lambda pre, fluents, domain: pre)
    plain = [plan_within(domain, init, goal, objects, k) for goal, k in cases]
    assert lean == plain == [False, True, True, False]
    assert lean_rows * 3 < sum(rows)
