"""What a focused solve does per irrelevant object: few Python calls, and the same facts, focus,
tests and solutions as the straightforward code (issue 10's focused(100) <= 1.5x focused(0))."""

from __future__ import annotations

import sys
import time

import pytest

from afford.benchmarks.toys.afford_toy import DOMAIN, check_plan, make_problem, make_scene
from afford.planner import Status, from_test, solve
from afford.planner.algorithms import (
    _seed_focus,
    real_within,
    run_algorithm,
    seed_focus,
    value_groups,
)
from afford.planner.backend import FastDownward
from afford.planner.domain import parse_domain
from afford.planner.engine import Engine
from afford.planner.evaluate import Evaluator, FactIndex
from afford.planner.logic import Atom, Fact
from afford.planner.optimize import plan_facts
from afford.planner.problem import compile_problem
from afford.planner.solution import Stats
from afford.planner.streams import StreamInstance, StreamSpec


def _python_calls(problem) -> tuple[int, object]:
    """Python function calls (and generator resumptions) of one solve, counted, not timed."""
    calls = 0

    def count(frame, event, arg):
        nonlocal calls
        if event == "call":
            calls += 1

    sys.setprofile(count)
    try:
        solution = solve(problem, "focused", max_time=120)
    finally:
        sys.setprofile(None)
    return calls, solution


def test_a_holding_solve_makes_few_more_python_calls_per_extra_object():
    """Seed 0 of the afford holding toy, 0 and 100 extra objects: main (e6c5447) made 354 more
    Python calls per extra object (one lazy test each, the seed focus and value groups made
    twice, generators per fact and per row); this code about 150."""
    solve(make_problem(make_scene(0, seed=1), "holding", seed=1), "focused", max_time=120)  # imports, caches
    counts = {}
    for n in (0, 100):
        scene = make_scene(n, seed=0)
        problem = make_problem(scene, "holding", seed=0)
        counts[n], solution = _python_calls(problem)
        assert solution.stats.status is Status.SOLVED
        check_plan(scene, problem, solution.plan)
    assert (counts[100] - counts[0]) / 100 <= 220


def _solved_engine(n: int, seed: int, goal: str = "holding") -> Engine:
    task = compile_problem(make_problem(make_scene(n, seed=seed), goal, seed=seed))
    engine = Engine(task, FastDownward(), time.monotonic() + 120, Stats())
    outcome = run_algorithm("focused", engine, max_iterations=None)
    assert outcome.status is Status.SOLVED
    return engine


@pytest.mark.parametrize("seed", [0, 1])
def test_real_within_and_plan_facts_are_the_filtered_real_facts_in_their_order(seed):
    engine = _solved_engine(40, seed)
    roots = engine.roots
    focus = seed_focus(engine)
    wider = set(focus) | value_groups(engine)[-1] | value_groups(engine)[3]
    for f in (focus, wider, set()):
        expected = [x for x in engine.real if all(roots.get(a, frozenset()) <= f for a in x.args)]
        assert list(real_within(engine, f)) == expected
    assert len(list(real_within(engine, wider))) > len(list(real_within(engine, focus)))
    plan = [("move", (engine.task.init[0].args[0], "v1", "v2"))]
    values = {"v1", "v2", engine.task.init[0].args[0]} | set(engine.task.table.constants)
    assert list(plan_facts(engine, plan)) == [x for x in engine.real if all(a in values for a in x.args)]


def test_the_seed_focus_and_value_groups_are_made_once_and_handed_out_as_copies():
    engine = _solved_engine(20, 0)
    first = seed_focus(engine)
    assert first == set(_seed_focus(engine))
    first.add("not-a-value")  # a Focused widens its copy
    assert "not-a-value" not in seed_focus(engine)
    groups = value_groups(engine)
    groups.clear()
    assert value_groups(engine)
    other = _solved_engine(0, 0, "midair")  # another engine: its own focus (the goal pose's)
    assert seed_focus(other) == set(_seed_focus(other)) and seed_focus(other) != seed_focus(engine)


def _test_instance(fn) -> StreamInstance:
    spec = StreamSpec("t", ("?x",), (Atom("p", ("?x",)),), (), (Atom("q", ("?x",)),))
    return StreamInstance(spec, ("a",), (1,), from_test(fn), 0)


def test_a_test_instance_is_called_once_and_gives_one_empty_output_when_it_holds():
    seen = []
    inst = _test_instance(lambda x: seen.append(x) or x == 1)
    assert inst.call() == [()] and inst.exhausted and inst.calls == 1
    assert inst.call() == [] and seen == [1] and inst.calls == 1
    failing = _test_instance(lambda x: False)
    assert failing.call() == [] and failing.exhausted


def test_a_test_that_raises_raises_once_and_is_not_called_again():
    """As when the test ran inside a generator: the error reaches the caller, and the next call
    finds the generator finished (no second call of the test)."""
    calls = []

    def broken(x):
        calls.append(x)
        raise RuntimeError("broken test")

    inst = _test_instance(broken)
    with pytest.raises(RuntimeError, match="broken test"):
        inst.call()
    assert inst.calls == 1 and not inst.exhausted
    assert inst.call() == [] and inst.exhausted and calls == [1]


def test_a_negated_test_in_a_join_is_asked_row_by_row_and_finds_the_first_blocking_row():
    """``UnsafeTraj`` over 6 poses, 2 of which collide: the oracle is asked about the poses in
    the index's order until the first collision (for ``first``, whose support names it), then
    (a new evaluator, all solutions) about every pose not certified yet, in order."""
    domain = parse_domain(DOMAIN)
    rows = [(f"o{i}", f"p{i}") for i in range(6)]
    facts = FactIndex([Fact("traj", ("t",))] + [Fact("atpose", r) for r in rows])
    free = {"p0", "p1", "p3", "p5"}
    tested = FactIndex()
    asked: list[str] = []

    def oracle(fact: Fact) -> None:
        asked.append(fact.args[2])
        if fact.args[2] in free:
            tested.add(fact)

    names = ["t", *(a for r in rows for a in r)]
    ev = Evaluator(domain, [facts, tested], dict.fromkeys(names, "object"), oracle=oracle,
                   oracle_predicates=frozenset({"cfreetrajpose"}))  # fmt: skip
    _, support = ev.first(Atom("unsafetraj", ("t",)))
    assert asked == ["p0", "p1", "p2"]
    assert Fact("atpose", ("o2", "p2")) in support
    ev2 = Evaluator(domain, [facts, tested], dict.fromkeys(names, "object"), oracle=oracle,
                    oracle_predicates=frozenset({"cfreetrajpose"}))  # fmt: skip
    asked.clear()
    body = domain.axioms["unsafetraj"][0].body.body  # inside its (exists (?o2 ?p2) ...)
    found = [b["?p2"] for b, _ in ev2.solutions(body, {"?t": "t"})]
    assert found == ["p2", "p4"]
    assert asked == ["p2", "p3", "p4", "p5"]  # p0 and p1 were certified free: not asked again


def test_a_fact_index_updated_by_discard_and_add_matches_one_built_from_the_same_dict():
    """check_plan keeps one index of the fluent facts and applies each step's effects to it."""
    facts = [Fact("at", (f"o{i}", f"p{i % 3}")) for i in range(6)] + [Fact("free", ("p1",))]
    index, state = FactIndex(facts), dict.fromkeys(facts)
    index.match("at", (None, "p1"))  # a position index, kept up to date from here on
    for f in (Fact("at", ("o1", "p1")), Fact("free", ("p1",)), Fact("at", ("o9", "p9"))):
        index.discard(f)
        state.pop(f, None)
    for f in (Fact("at", ("o1", "p1")), Fact("at", ("o2", "p2")), Fact("free", ("p2",))):
        index.add(f)
        state[f] = None
    fresh = FactIndex(state)
    assert [f for f in index if f.predicate == "at"] == [f for f in fresh if f.predicate == "at"]
    assert set(index) == set(fresh) and len(index) == len(fresh)
    for pattern in [(None, "p1"), ("o1", None), (None, "p2"), ("o1", "p1"), (None, None)]:
        assert index.match("at", pattern) == fresh.match("at", pattern)
    assert Fact("free", ("p1",)) not in index and Fact("free", ("p2",)) in index
