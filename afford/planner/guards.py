"""Per-state disabling of a ``:fluents`` stream that failed in the initial state.

A fluent stream's optimistic result (plan-motion's ``(Motion ?q1 ?t ?q2)``) is one placeholder
per input tuple, used by the search in any state. When its instance fails in the state it is
called in, disabling the instance everywhere is too much (the xfail of the fluent example: the
pick of b1 fails while b2 is on the table, and is needed once b2 is picked), and re-enabling it
everywhere when no plan is left is too little: the search proposes it again in the state where
it failed (Task 2: the walk from the start to a pick position of the target behind the blocker,
one search after every re-enabling; learned seed 44, 18 of 24 optimistic plans).

What the search is told here covers the one state every plan starts in. When the first such
failure is to be guarded, :meth:`afford.planner.algorithms.Focused._guard_domain` rewrites the
task's domain (once a solve: rewriting every task cost Tasks 2 and 3 about 3% of their CPU in the
plan checks, for nothing in most solves). The domain gets, for each fluent stream ``F`` (with
outputs):

- a nullary fluent ``(afford-unchanged-F)``, put in a search's init facts when a result of ``F``
  failed at init, and deleted by every action that adds or deletes one of ``F``'s fluent
  predicates: it holds exactly while those predicates are as in the initial state (or a
  conservative under-approximation: an action that re-adds what it deleted still clears it);
- for each of ``F``'s certified predicates ``P``, a static ``(afford-fails-at-init-P ...)``, the
  derived ``(afford-blocked-P ...)``, true of them while ``(afford-unchanged-F)`` holds, and on
  every action whose precondition needs ``P`` (a top-level conjunct) the guard
  ``(not (afford-blocked-P args))``. (Written as ``(or (not flag) (not (fails ...)))`` in the
  precondition, the translator split ``move`` in two and grounded both: Task 2 hand, 8 seeds,
  translation 1.18 -> 1.83 s; the axiom is grounded on the few fails-at-init facts only.)

:class:`afford.planner.algorithms.Focused` adds ``afford-fails-at-init-P`` facts for the
placeholders of instances that failed in the initial state. With none, the guards are false
atoms that :func:`afford.planner.analysis.relevant_domain` folds away, so the search domain is
the one printed before (2026-12-20).
"""

from __future__ import annotations

import dataclasses

from afford.planner.domain import Axiom, Domain, Predicate
from afford.planner.logic import And, Atom, Not
from afford.planner.problem import Task
from afford.planner.streams import StreamSpec

PREFIX = "afford-"


def unchanged_predicate(stream: str) -> str:
    """The nullary fluent that holds while ``stream``'s fluent predicates are as at init."""
    return f"{PREFIX}unchanged-{stream}"


def fails_predicate(predicate: str) -> str:
    """The static predicate naming optimistic ``predicate`` facts that fail at init."""
    return f"{PREFIX}fails-at-init-{predicate}"


def blocked_predicate(predicate: str) -> str:
    """The derived predicate: an optimistic ``predicate`` fact failed at init, and it is init."""
    return f"{PREFIX}blocked-{predicate}"


def guarded_streams(task: Task) -> list[StreamSpec]:
    """The fluent streams with outputs, whose failures at init the domain can express."""
    return [s for s in task.streams.values() if s.fluents and not s.is_test]


def guard_initial_state(task: Task) -> Task:
    """``task`` with its domain rewritten as the module says (unchanged if no stream needs it)."""
    specs = guarded_streams(task)
    if not specs:
        return task
    domain = task.domain
    predicates = dict(domain.predicates)
    actions = dict(domain.actions)
    axioms = dict(domain.axioms)
    for spec in specs:
        flag = unchanged_predicate(spec.name)
        predicates[flag] = Predicate(flag, (), flag)
        certified = {a.predicate for a in spec.certified}
        for pred in certified:
            params = domain.predicates[pred].params
            variables = tuple(p for p, _ in params)
            fails, blocked = fails_predicate(pred), blocked_predicate(pred)
            predicates[fails] = Predicate(fails, params, fails)
            predicates[blocked] = Predicate(blocked, params, blocked)
            axioms[blocked] = [Axiom(blocked, params, And((Atom(flag, ()), Atom(fails, variables))))]
        for act_name, act in actions.items():
            pre = act.precondition
            parts = pre.parts if isinstance(pre, And) else (pre,)
            guards = tuple(Not(Atom(blocked_predicate(a.predicate), a.args))
                           for a in parts if isinstance(a, Atom) and a.predicate in certified)  # fmt: skip
            delete = act.delete
            if any(a.predicate in spec.fluents for a in (*act.add, *act.delete)):
                delete = (*delete, Atom(flag, ()))
            if guards:
                act = dataclasses.replace(act, precondition=And((*parts, *guards)))
            actions[act_name] = dataclasses.replace(act, delete=delete)
    new_domain: Domain = dataclasses.replace(domain, predicates=predicates, actions=actions, axioms=axioms)
    out = dataclasses.replace(task, domain=new_domain, predicates={**task.predicates, **{
        k: v for k, v in predicates.items() if k not in domain.predicates}})  # fmt: skip
    return out
