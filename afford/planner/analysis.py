"""Cheap static analyses: can the goal be reached even optimistically? (lifted, per predicate)"""

from __future__ import annotations

import dataclasses
import operator

from afford.planner.domain import Domain
from afford.planner.guards import PREFIX as GUARD_PREFIX
from afford.planner.logic import TRUE, And, Atom, Exists, Forall, Formula, Not, Or, atoms_of
from afford.planner.problem import Task


def _positive_preds(formula: Formula, task: Task, derived_ok: set[str]) -> set[str]:
    return {a.predicate for a, pos in atoms_of(formula) if pos and a.predicate not in derived_ok}


def unreachable_goal_facts(task: Task) -> list[str]:
    """Positive goal facts that no sequence of actions and streams could make true.

    Over-approximate (ignores arguments and negation), so an empty list proves nothing; a
    non-empty list proves the goal unreachable.
    """
    domain = task.domain
    reach = {f.predicate for f in task.init}
    changed = True
    while changed:
        changed = False
        for spec in task.streams.values():
            if all(a.predicate in reach for a in spec.domain):
                for a in spec.certified:
                    if a.predicate not in reach:
                        reach.add(a.predicate)
                        changed = True
        for pred, axioms in domain.axioms.items():
            if pred in reach:
                continue
            for ax in axioms:
                if _disjunct_reachable(ax.body, reach, task):
                    reach.add(pred)
                    changed = True
                    break
        for act in domain.actions.values():
            if _disjunct_reachable(act.precondition, reach, task):
                for a in act.add:
                    if a.predicate not in reach:
                        reach.add(a.predicate)
                        changed = True
    producible = {a.predicate for act in domain.actions.values() for a in act.add}
    producible |= {a.predicate for s in task.streams.values() for a in s.certified}
    producible |= set(domain.axioms)
    init = set(task.init)
    out = []
    for atom in _goal_conjuncts(task.goal):
        pred = task.predicates[atom.predicate]
        text = "(" + " ".join([pred.display, *(_show(task, a) for a in atom.args)]) + ")"
        if atom.predicate not in reach:
            if atom.predicate in producible:
                out.append(f"{text}: {pred.display} is never reachable from the initial facts")
            else:
                out.append(f"{text}: no action adds {pred.display} and no stream certifies it")
        elif atom.predicate not in producible and not any(a.startswith("?") for a in atom.args):
            from afford.planner.logic import Fact

            if Fact(atom.predicate, atom.args) not in init:
                out.append(f"{text}: not in init, and no action adds or stream certifies {pred.display}")
    return out


def _show(task: Task, name: str) -> str:
    if name.startswith("?"):
        return name
    value = task.table.value_of(name)
    return value if isinstance(value, str) else f"{value!r:.40}"


def _disjunct_reachable(formula: Formula, reach: set[str], task: Task) -> bool:
    from afford.planner.logic import And, Exists, Forall, Or

    if isinstance(formula, Atom):
        return formula.predicate in reach or formula.predicate.startswith("__")
    if isinstance(formula, Not):
        return True
    if isinstance(formula, And):
        return all(_disjunct_reachable(p, reach, task) for p in formula.parts)
    if isinstance(formula, Or):
        return any(_disjunct_reachable(p, reach, task) for p in formula.parts)
    if isinstance(formula, Exists | Forall):
        return _disjunct_reachable(formula.body, reach, task)
    return True


def _goal_conjuncts(goal: Formula) -> list[Atom]:
    from afford.planner.logic import And

    if isinstance(goal, Atom):
        return [goal]
    if isinstance(goal, And):
        out: list[Atom] = []
        for p in goal.parts:
            out.extend(_goal_conjuncts(p))
        return out
    return []


# -- relevance: the part of the domain a search over given facts can use ------------------------
_FALSE = Or(())


def relevant_domain(domain: Domain, present: frozenset[str], keep: frozenset[str] = frozenset()) -> Domain:
    """The domain without the actions and axioms that cannot apply to a problem whose initial
    facts use only the predicates ``present``: an action needing a predicate no fact has, no kept
    action adds and no kept axiom derives is dropped, and so is every axiom body that needs one;
    then ``(not p)`` of such a predicate is true and left out. Predicates in ``keep`` (test
    predicates, which the search domain makes optimistic over placeholders) count as present.

    Sound (whatever a plan of the full domain can do, one of the pruned domain can), and it
    saves Fast Downward's translator the work on rooms a problem has nothing in, e.g. the
    cabinet actions in a room without cabinets (about 30% of its time on Task 1, measured).
    """
    impossible: frozenset[str] = frozenset()
    while True:
        actions = {}
        for name, act in domain.actions.items():
            pre = _simplify(act.precondition, impossible)
            if pre is act.precondition:  # unchanged: the action as it is (an equal copy before)
                actions[name] = act
            elif pre != _FALSE:
                actions[name] = dataclasses.replace(act, precondition=pre)
        axioms = {}
        for pred, axs in domain.axioms.items():
            kept = [ax if b is ax.body else dataclasses.replace(ax, body=b)
                    for ax in axs if (b := _simplify(ax.body, impossible)) != _FALSE]  # fmt: skip
            if kept:
                axioms[pred] = kept
        possible = present | keep | {a.predicate for act in actions.values() for a in act.add} | set(axioms)
        now = frozenset(p for p in domain.predicates if p not in possible)
        if now == impossible:
            # afford.planner.guards' predicates, when no fact has them, leave no trace: deleting
            # what cannot hold does nothing, and the printed domain is the one without guards
            guards = {p for p in impossible if p.startswith(GUARD_PREFIX)}
            if guards:
                actions = {n: dataclasses.replace(a, delete=tuple(d for d in a.delete if d.predicate not in guards))
                           for n, a in actions.items()}  # fmt: skip
                predicates = {k: v for k, v in domain.predicates.items() if k not in guards}
                return dataclasses.replace(domain, actions=actions, axioms=axioms, predicates=predicates)
            return dataclasses.replace(domain, actions=actions, axioms=axioms)
        impossible = now


def _simplify(formula: Formula, false: frozenset[str]) -> Formula:
    """``formula`` with the atoms of ``false`` predicates replaced by false, then folded.

    Dispatched on the exact class (the formula classes have no subclasses) with the classes
    imported once: it runs for every part of every action and axiom, once per round of
    :func:`relevant_domain` and twice a solve (about 600 calls a Task 3 solve)."""
    kind = type(formula)
    if kind is Atom:
        return _FALSE if formula.predicate in false else formula
    if kind is Not:
        body = _simplify(formula.body, false)
        return TRUE if body == _FALSE else _FALSE if body == TRUE else formula if body is formula.body else Not(body)
    if kind is And:
        parts = [_simplify(p, false) for p in formula.parts]
        if _FALSE in parts:
            return _FALSE
        parts = [p for p in parts if p != TRUE]
        return parts[0] if len(parts) == 1 else _same_or(formula, parts, And)
    if kind is Or:
        parts = [_simplify(p, false) for p in formula.parts]
        if TRUE in parts:
            return TRUE
        parts = [p for p in parts if p != _FALSE]
        return parts[0] if len(parts) == 1 else _same_or(formula, parts, Or)
    if kind is Exists:
        body = _simplify(formula.body, false)
        return _FALSE if body == _FALSE else formula if body is formula.body else Exists(formula.variables, body)
    if kind is Forall:
        body = _simplify(formula.body, false)
        return TRUE if body == TRUE else formula if body is formula.body else Forall(formula.variables, body)
    return formula


def _same_or(formula: And | Or, parts: list[Formula], kind: type) -> Formula:
    """``kind(tuple(parts))``, or ``formula`` itself when ``parts`` are its own parts (the same
    objects): an equal formula, and the callers then keep the action or axiom as it is (no
    ``dataclasses.replace``), and the evaluator's caches by identity keep their entries."""
    old = formula.parts
    if len(parts) == len(old) and all(map(operator.is_, parts, old)):
        return formula
    return kind(tuple(parts))
