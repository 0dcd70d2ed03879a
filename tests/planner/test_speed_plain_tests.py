"""A plan check's lazy tests through ``engine.PlainTest`` (tc11) answer as the general path
did: ``Engine.test_oracle`` as it was at cd416e8 (``Engine.instance``, ``Engine.call``,
``StreamInstance.call``) is kept here, and twin engines, one each way, make the same checks,
test calls (in order), real facts, complexities, stats and instances."""

from __future__ import annotations

import time

import pytest

from afford.planner import PDDLProblem, from_fn, from_test
from afford.planner.backend import FastDownward
from afford.planner.engine import Budget, Engine, _picker
from afford.planner.evaluate import FactIndex
from afford.planner.logic import Fact
from afford.planner.problem import compile_problem
from afford.planner.solution import Stats

from .test_speed_same_answers import _solved, record_tests


def oracle_before(engine: Engine, fact: Fact) -> bool:
    """``Engine.test_oracle`` at cd416e8; whether ``fact`` is real after (what its caller in
    check_plan asked next)."""
    real = engine.real
    for spec, atom in engine._tests_by_predicate.get(fact.predicate, ()):
        binding: dict[str, str] = {}
        ok = True
        for var, val in zip(atom.args, fact.args, strict=True):
            if var.startswith("?"):
                if binding.setdefault(var, val) != val:
                    ok = False
            elif var != val:
                ok = False
        if not ok:
            continue
        inputs = tuple([binding.get(i) for i in spec.inputs])
        if None in inputs:
            continue
        dom = [Fact(a.predicate, tuple([binding.get(x, x) for x in a.args])) for a in spec.domain]
        if not all([f in real for f in dom]):
            continue
        inst = engine.instance(spec, inputs, dom=dom)
        if inst.calls == 0 and engine.remaining() > 0 and engine.streams_left():
            engine.call(inst)
        if fact in real:
            return True
    return fact in real


def state(engine: Engine) -> tuple:
    """What a test call leaves behind, comparable across twin engines."""
    name_of = engine.task.table.name_of
    stats = {k: (s.calls, s.successes) for k, s in engine.stats.streams.items()}
    instances = [
        (k, i.calls, i.exhausted, i.results, i.base_complexity, i.fluent_values, tuple(map(name_of, i.values)))
        for k, i in engine.instances.items()
    ]
    return (list(engine.real), engine.log, list(engine.complexity.items()), engine.stream_calls, stats, instances)


def _untested(n: int, seed: int, goal: str):
    """An engine after a solve, its tests not yet called (as test_speed_same_answers does)."""
    engine, plan = _solved(n, seed, goal)
    engine.instances = {k: v for k, v in engine.instances.items() if not v.spec.is_test}
    engine.real = FactIndex(f for f in engine.real if f.predicate not in engine.test_predicates)
    return engine, plan


@pytest.mark.parametrize("n,seed,goal", [(6, 0, "holding"), (12, 3, "holding"), (4, 2, "midair")])
@pytest.mark.parametrize("limit", ["none", "budget", "deadline", "copy"])
def test_plain_tests_make_the_same_calls_facts_and_stats_as_the_general_path(n, seed, goal, limit):
    out = []
    for before in (False, True):
        engine, plan = _untested(n, seed, goal)
        calls = record_tests(engine)
        if before:
            engine.test_oracle = lambda fact, engine=engine: oracle_before(engine, fact)
        if limit == "budget":  # spent in the middle of the check
            engine.budget = Budget(max_stream_calls=engine.stream_calls + 5)
        elif limit == "deadline":
            engine.deadline = time.monotonic() - 1
        facts = FactIndex(engine.real) if limit == "copy" else engine.real  # tested layer used
        checks = [engine.check_plan(plan, facts, lazy_tests=True)]
        checks.append(engine.check_plan(plan, facts, lazy_tests=True))  # instances made: none called
        out.append((checks, calls, state(engine)))
    assert out[0] == out[1]
    if limit == "none":
        assert out[0][0][0].ok and out[0][1]
    if limit == "budget":
        assert len(out[0][1]) == 5


DOMAIN = """
(define (domain plain)
  (:requirements :strips :derived-predicates)
  (:constants c0)
  (:predicates (Val ?x) (Ok ?x ?y) (Same ?x ?y ?z) (Odd ?x))
  (:action noop :parameters (?x) :precondition (and (Val ?x)) :effect (and)))
"""
STREAMS = """
(define (stream plain)
  (:stream test-ok :inputs (?x ?y) :domain (and (Val ?x) (Val ?y)) :certified (Ok ?y ?x))
  (:stream test-same :inputs (?x) :domain (Val ?x) :certified (and (Same ?x ?x c0) (Ok ?x c0)))
  (:stream test-odd :inputs (?x) :domain (Val ?x) :certified (Odd ?x)))
"""


def _twins():
    def ok(x, y):
        return (x + y) % 3 != 0

    def same(x):
        if x == 4:
            raise RuntimeError("the test raised")
        return x % 2 == 0

    stream_map = {"test-ok": from_test(ok), "test-same": from_test(same), "test-odd": from_fn(lambda x: () if x % 2 else None)}
    init = [("Val", v) for v in (0, 1, 2, 3, 4, 5)]
    engines = []
    for _ in range(2):
        task = compile_problem(PDDLProblem(DOMAIN, {"c0": 0}, STREAMS, stream_map, init, ("Val", 1)))
        engines.append(Engine(task, FastDownward(), time.monotonic() + 60, Stats()))
    return engines


def test_constants_repeated_variables_a_raising_test_and_a_function_test_as_the_general_path():
    new, old = _twins()
    names = [new.task.table.name_of(v) for v in (0, 1, 2, 3, 4, 5)] + ["c0", "zz"]
    assert names == [old.task.table.name_of(v) for v in (0, 1, 2, 3, 4, 5)] + ["c0", "zz"]
    asked = [Fact("ok", (a, b)) for a in names for b in names]
    asked += [Fact("same", (a, b, c)) for a in names for b in names for c in ("c0", names[1])]
    asked += [Fact("odd", (a,)) for a in names]
    answers: list[list] = [[], []]
    for engine, out in ((new, answers[0]), (old, answers[1])):
        for fact in asked:
            try:
                if engine is old:
                    out.append(oracle_before(engine, fact))
                else:
                    out.append(engine.test_oracle(fact))
            except RuntimeError as e:
                out.append(str(e))
        out.append(state(engine))
    assert answers[0] == answers[1]
    assert "the test raised" in answers[0] and True in answers[0] and False in answers[0]


@pytest.mark.parametrize("sources", [[], [0], [2], [1, 2], [0, 1, 2, 3], [2, 0], [3, 1, 2], ["c", 1], [1, "?x", 0]])
def test_a_picker_gives_the_tuple_of_its_sources(sources):
    args = ("a", "b", "c", "d")
    assert _picker(list(sources))(args) == tuple(args[x] if type(x) is int else x for x in sources)
