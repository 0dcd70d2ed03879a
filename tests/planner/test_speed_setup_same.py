"""A solve's per-object setup (reading init facts, the engine's roots, the seed focus, the value
groups, the focused real facts) gives what the straightforward code before gave: the code of
main cd416e8 is kept here as the reference (issue 10's focused(100) <= 1.5x focused(0))."""

from __future__ import annotations

import time

import numpy as np
import pytest

from afford.benchmarks.toys import one_d
from afford.benchmarks.toys.afford_toy import make_problem, make_scene
from afford.planner import PDDLProblem, from_gen_fn, from_test
from afford.planner.algorithms import (
    _seed_focus,
    _value_groups,
    real_where,
    real_within,
    seed_focus,
    value_groups,
)
from afford.planner.backend import FastDownward
from afford.planner.engine import Engine
from afford.planner.errors import ProblemError
from afford.planner.logic import Fact
from afford.planner.problem import Task, _Described, _fact, _function_value, compile_problem
from afford.planner.solution import Stats


# -- the code before ------------------------------------------------------------------------
def read_init_before(task: Task, init) -> None:
    seen: set[Fact] = set()
    for item in init:
        if isinstance(item, tuple | list) and item and item[0] == "=":
            _function_value(task, item)
            continue
        fact = _fact(task, item, "init")
        if fact not in seen:
            seen.add(fact)
            task.init.append(fact)


def seed_focus_before(engine: Engine) -> frozenset[str]:
    neighbours: dict[str, set[str]] = {}
    for fact in engine.task.init:
        for a in fact.args:
            neighbours.setdefault(a, set()).update(x for x in fact.args if x != a)
    focus = set(engine.task.goal_names)
    for g in engine.task.goal_names:
        focus |= neighbours.get(g, set())
    focus |= {v for v, n in neighbours.items() if not n}
    return frozenset({r for v in focus for r in engine.roots.get(v, frozenset((v,)))})


def value_groups_before(engine: Engine) -> tuple[frozenset[str], ...]:
    parent: dict[str, str] = {}

    def find(x: str) -> str:
        while parent.setdefault(x, x) != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for fact in engine.task.init:
        names = [a for a in fact.args if a not in engine.task.table.constants]
        for a in names[1:]:
            parent[find(a)] = find(names[0])
        for a in names[:1]:
            find(a)
    groups: dict[str, set[str]] = {}
    for v in parent:
        groups.setdefault(find(v), set()).add(v)
    return tuple(frozenset(g) for g in groups.values())


def roots_before(task: Task) -> dict[str, frozenset[str]]:
    roots: dict[str, frozenset[str]] = {}
    for fact in task.init:
        for a in fact.args:
            roots.setdefault(a, frozenset() if a in task.table.constants else frozenset((a,)))
    for a in task.goal_names:
        roots.setdefault(a, frozenset() if a in task.table.constants else frozenset((a,)))
    return roots


# -- problems ---------------------------------------------------------------------------------
TYPED = """
(define (domain typed)
  (:requirements :strips :typing)
  (:types block - object heavy - block place - object)
  (:constants table - place)
  (:predicates (Block ?b - block) (Heavy ?b - heavy) (On ?b - block ?p - place) (Near ?a - object ?b - object)
    (Clear ?p - place) (Tri ?a ?b ?c) (Done))
  (:action finish :parameters (?b - block) :precondition (On ?b table) :effect (Done)))
"""


def _problems():
    out = []
    for goal in ("holding", "midair"):
        for n in (0, 7, 100):
            for seed in (0, 3):
                out.append(make_problem(make_scene(n, seed=seed), goal, seed=seed))
    for n in (0, 100):
        out.append(one_d.make_problem(one_d.make_world(n, seed=1), seed=1))
    pose = np.array([0.5, 0.25])
    init = [("Block", "b1"), ("Heavy", "b1"), ("Block", "b1"), ("On", "b1", "table"), ("Clear", "table"),
            ["Near", "b1", "B2"], ("Near", "b2", "table"), ("Heavy", "b2"), ("On", "b2", "table"),
            ("Near", pose, pose.copy()), ("Near", "b1", "b1"), ("Done",), ("Near", 3, (1, 2)),
            ("Near", "Table", "b3"), ("Block", "b3"), ("Tri", "x", "x", "x"), ("Tri", "y", "y", "z"),
            ("Tri", "w", "w", "w"), ("Near", "w", "u")]  # fmt: skip
    out.append(PDDLProblem(TYPED, {}, None, {}, init, ("Done",)))
    out.append(PDDLProblem(TYPED, {}, None, {}, init, ("and", ("Near", "b3", "y"), ("Clear", "table"))))
    return out


PROBLEMS = _problems()


def _engine(task: Task) -> Engine:
    return Engine(task, FastDownward(), time.monotonic() + 60, Stats())


@pytest.mark.parametrize("i", range(len(PROBLEMS)))
def test_init_facts_names_and_types_are_those_read_fact_by_fact(i):
    problem = PROBLEMS[i]
    task = compile_problem(problem)
    reference = compile_problem(problem)  # the same domain, streams and table, init read again as before
    reference.init.clear()
    reference.object_types = {n: t for n, t in reference.object_types.items() if n in reference.domain.constants}
    reference.table = compile_problem(PDDLProblem(problem.domain_pddl, problem.constant_map, problem.stream_pddl,
                                                  problem.stream_map, [], ("and",))).table  # fmt: skip
    read_init_before(reference, problem.init)
    assert [(f.predicate, f.args) for f in task.init] == [(f.predicate, f.args) for f in reference.init]
    assert list(task.object_types.items())[: len(reference.object_types)] == list(reference.object_types.items())
    for name in reference.table._values:
        assert task.table.value_of(name) is reference.table.value_of(name)


@pytest.mark.parametrize("i", range(len(PROBLEMS)))
def test_roots_seed_focus_value_groups_and_focused_facts_are_those_before(i):
    task = compile_problem(PROBLEMS[i])
    engine = _engine(task)
    assert list(engine.roots.items()) == list(roots_before(task).items())
    assert _seed_focus(engine) == seed_focus_before(engine)
    assert _value_groups(engine) == value_groups_before(engine)
    for focus in (seed_focus(engine), set(engine.roots), set()):
        assert list(real_within(engine, focus)) == list(real_where(engine, lambda a, f=focus: engine.roots.get(a, frozenset()) <= f))


def _growing():
    def poses(o):
        for k in range(50):
            yield (f"{o}-p{k}",)

    domain = """(define (domain g) (:requirements :strips)
      (:predicates (Obj ?o) (Pose ?o ?p) (At ?o ?p) (Ok ?o ?p) (Mark ?x) (Tag ?o ?c)) (:constants c)
      (:action go :parameters (?o ?p) :precondition (and (Pose ?o ?p) (Ok ?o ?p)) :effect (At ?o ?p)))"""
    streams = """(define (stream g)
      (:stream sample :inputs (?o) :domain (Obj ?o) :outputs (?p) :certified (and (Pose ?o ?p) (Tag ?p c)))
      (:stream ok :inputs (?o ?p) :domain (Pose ?o ?p) :certified (Ok ?o ?p)))"""
    init = [("Obj", f"o{i}") for i in range(6)]  # the constant c in no init fact: no roots
    return PDDLProblem(domain, {}, streams, {"sample": from_gen_fn(poses), "ok": from_test(lambda o, p: True)},
                       init, ("At", "o0", "o0-p0"))  # fmt: skip


def test_focused_facts_kept_per_focus_follow_the_facts_streams_add():
    """The kept view is brought up to date with each stream result, in the real facts' order,
    and a constant (``c``, no roots when first seen) that later gets roots makes it anew."""
    task = compile_problem(_growing())
    engine = _engine(task)
    focus = {"o0", "o2", "o-none"}

    def expected():
        return list(real_where(engine, lambda a: engine.roots.get(a, frozenset()) <= focus))

    assert list(real_within(engine, focus)) == expected()
    sample, ok = task.streams["sample"], task.streams["ok"]
    for round_ in range(3):
        for o in ("o0", "o1", "o2"):
            engine.call(engine.instance(sample, (o,)))
            assert list(real_within(engine, focus)) == expected()
        for fact in [f for f in engine.real if f.predicate == "pose"]:
            engine.call(engine.instance(ok, fact.args))
        assert list(real_within(engine, focus)) == expected()
        assert list(real_within(engine, frozenset(focus))) == expected()
        focus = focus | {"o1"} if round_ == 0 else focus
    assert "c" not in engine.roots
    engine.roots["c"] = frozenset({"o5"})  # as a stream's output named c would: the view is made anew
    assert list(real_within(engine, focus)) == expected()


def test_a_bad_init_fact_after_good_ones_of_its_predicate_raises_as_before():
    good = [("Block", "b1"), ("On", "b1", "table")]
    for bad, words in [(("On", "b1"), "has 1 argument"), (("On", "table", "b1"), "used both as"),
                       (("Nope", "b1"), "undeclared predicate"), ("Block", "expected a fact tuple")]:  # fmt: skip
        with pytest.raises(ProblemError, match=words) as now:
            compile_problem(PDDLProblem(TYPED, {}, None, {}, [*good, bad], ("Done",)))
        task = compile_problem(PDDLProblem(TYPED, {}, None, {}, [], ("and",)))
        with pytest.raises(ProblemError) as before:
            read_init_before(task, [*good, bad])
        assert str(now.value) == str(before.value)
    assert str(_Described("init", ("On", "b1", "table"))) == "init fact (On b1 table)"


def test_a_value_named_once_per_object_keeps_equal_values_one_name():
    """Arrays equal in content are one value (one name) whether they are one object or two."""
    p, q = np.array([1.0, 2.0]), np.array([1.0, 2.0])
    task = compile_problem(PDDLProblem(TYPED, {}, None, {}, [("Near", p, q), ("Near", q, p), ("Near", "b1", p)],
                                       ("Done",)))  # fmt: skip
    assert len(task.init) == 2 and task.init[0].args[0] == task.init[0].args[1]
    engine = _engine(task)
    assert value_groups(engine) == [frozenset({"b1", task.init[0].args[0]})]
    assert _seed_focus(engine) == seed_focus_before(engine) == frozenset()
