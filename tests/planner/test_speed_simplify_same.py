"""The relevance pruning's folding and the evaluator's quantifier bookkeeping give the same
answers as the code they replaced (kept here as the reference), on afford's domain."""

from __future__ import annotations

import dataclasses
import itertools
from pathlib import Path

import afford
from afford.planner.analysis import _FALSE, _simplify, relevant_domain
from afford.planner.domain import parse_domain
from afford.planner.evaluate import _exists_parts, free_vars, normalize
from afford.planner.guards import PREFIX as GUARD_PREFIX
from afford.planner.logic import TRUE, And, Atom, Exists, Forall, Not, Or

AFFORD = parse_domain((Path(afford.__file__).parent / "domain" / "domain.pddl").read_text())


def _old_simplify(formula, false):  # as at ffb5b93
    if isinstance(formula, Atom):
        return _FALSE if formula.predicate in false else formula
    if isinstance(formula, Not):
        body = _old_simplify(formula.body, false)
        return TRUE if body == _FALSE else _FALSE if body == TRUE else Not(body)
    if isinstance(formula, And):
        parts = [_old_simplify(p, false) for p in formula.parts]
        if _FALSE in parts:
            return _FALSE
        parts = [p for p in parts if p != TRUE]
        return parts[0] if len(parts) == 1 else And(tuple(parts))
    if isinstance(formula, Or):
        parts = [_old_simplify(p, false) for p in formula.parts]
        if TRUE in parts:
            return TRUE
        parts = [p for p in parts if p != _FALSE]
        return parts[0] if len(parts) == 1 else Or(tuple(parts))
    if isinstance(formula, Exists):
        body = _old_simplify(formula.body, false)
        return _FALSE if body == _FALSE else Exists(formula.variables, body)
    if isinstance(formula, Forall):
        body = _old_simplify(formula.body, false)
        return TRUE if body == TRUE else Forall(formula.variables, body)
    return formula


def _old_relevant_domain(domain, present, keep=frozenset()):  # as at ffb5b93
    impossible = frozenset()
    while True:
        actions = {}
        for name, act in domain.actions.items():
            pre = _old_simplify(act.precondition, impossible)
            if pre != _FALSE:
                actions[name] = dataclasses.replace(act, precondition=pre)
        axioms = {}
        for pred, axs in domain.axioms.items():
            kept = [dataclasses.replace(ax, body=b) for ax in axs if (b := _old_simplify(ax.body, impossible)) != _FALSE]
            if kept:
                axioms[pred] = kept
        possible = present | keep | {a.predicate for act in actions.values() for a in act.add} | set(axioms)
        now = frozenset(p for p in domain.predicates if p not in possible)
        if now == impossible:
            guards = {p for p in impossible if p.startswith(GUARD_PREFIX)}
            if guards:
                actions = {n: dataclasses.replace(a, delete=tuple(d for d in a.delete if d.predicate not in guards))
                           for n, a in actions.items()}  # fmt: skip
                predicates = {k: v for k, v in domain.predicates.items() if k not in guards}
                return dataclasses.replace(domain, actions=actions, axioms=axioms, predicates=predicates)
            return dataclasses.replace(domain, actions=actions, axioms=axioms)
        impossible = now


def _formulas():
    out = [a.precondition for a in AFFORD.actions.values()]
    out += [ax.body for axs in AFFORD.axioms.values() for ax in axs]
    # the constants and one-part conjunctions the folding removes, nested
    p, q = Atom("AtConf", ("?q",)), Atom("Holding", ("?o",))
    out += [And((p,)), And((TRUE, p)), Or((_FALSE, q)), Not(And(())), Not(Or(())), Exists((("?x", "object"),), And((p, TRUE))),
            Forall((("?x", "object"),), Or((q,))), And((And((p, q)), Or((p, And(()))))), TRUE, _FALSE]  # fmt: skip
    return out


def test_simplify_folds_every_formula_as_before_for_each_set_of_false_predicates():
    preds = sorted({*AFFORD.predicates, "AtConf", "Holding"})
    sets = [frozenset()] + [frozenset({p}) for p in preds] + [frozenset(c) for c in itertools.combinations(preds[:8], 3)]
    for formula in _formulas():
        for false in sets:
            assert _simplify(formula, false) == _old_simplify(formula, false), (formula, false)


def test_simplify_returns_the_formula_itself_when_nothing_folds():
    for formula in [a.precondition for a in AFFORD.actions.values()]:
        assert _simplify(formula, frozenset()) is formula
    changed = And((Atom("AtConf", ("?q",)), TRUE))
    assert _simplify(changed, frozenset()) is not changed


def test_relevant_domain_is_the_old_one_for_the_predicates_of_each_room():
    preds = sorted(AFFORD.predicates)
    presents = [frozenset(preds), frozenset(), frozenset(preds[::2]), frozenset(preds[1::2]),
                frozenset(p for p in preds if p not in {"Openable", "IsOpen", "IsClosed", "InsideAt"})]  # fmt: skip
    for present in presents:
        for keep in (frozenset(), frozenset({"CFreeTrajPose", "CFreePosePose"})):
            assert relevant_domain(AFFORD, present, keep) == _old_relevant_domain(AFFORD, present, keep)


def test_exists_parts_are_its_variables_in_order_and_its_free_variables():
    for axs in AFFORD.axioms.values():
        for ax in axs:
            body = normalize(ax.body)
            stack = [body]
            while stack:
                f = stack.pop()
                if isinstance(f, Exists):
                    names, free = _exists_parts(f)
                    assert names == tuple(n for n, _ in f.variables)
                    assert free == free_vars(f)
                    assert _exists_parts(f) == (names, free)  # again, from the cache
                    stack.append(f.body)
                elif isinstance(f, Not):
                    stack.append(f.body)
                elif isinstance(f, And | Or):
                    stack.extend(f.parts)


def _join_before(ev, atom, b):  # Evaluator._atom's join of a non-derived atom as at ffb5b93
    from afford.planner.evaluate import _unify
    from afford.planner.logic import Fact

    args = tuple(b.get(a, a) for a in atom.args)
    pattern = tuple(None if a.startswith("?") else a for a in args)
    out, seen = [], set()
    for layer in ev.layers:
        for row in layer.match(atom.predicate, pattern):
            if row in seen:
                continue
            seen.add(row)
            b2 = _unify(args, row, b)
            if b2 is not None:
                out.append((b2, (Fact(atom.predicate, row),)))
    return out


def test_a_join_binds_and_supports_as_before_with_repeated_and_bound_variables():
    import random

    from afford.planner.evaluate import Evaluator, FactIndex
    from afford.planner.logic import Fact

    rng = random.Random(0)
    objs = ["a", "b", "c", "d"]
    facts = [Fact("R", (rng.choice(objs), rng.choice(objs), rng.choice(objs))) for _ in range(40)]
    facts += [Fact("R", ("a", "a", "a")), Fact("R", ("b", "c", "b"))]
    domain = dataclasses.replace(AFFORD, predicates={**AFFORD.predicates}, axioms={})
    one = Evaluator(domain, [FactIndex(facts)], dict.fromkeys(objs, "object"))
    # three layers that share rows (a plan check's static facts, tests and state)
    three = Evaluator(domain, [FactIndex(facts[:20]), FactIndex(facts[10:30]), FactIndex(facts[25:])],
                      dict.fromkeys(objs, "object"))  # fmt: skip
    terms = ["?x", "?y", "?z", "a", "b"]
    bindings = [{}, {"?x": "a"}, {"?y": "c", "?w": "d"}, {"?x": "?y"}, {"?x": "?y", "?y": "b"}]
    seen_free = seen_repeated = 0
    for args in itertools.product(terms, repeat=3):
        atom = Atom("R", args)
        for b, ev in itertools.product(bindings, (one, three)):
            got = list(ev._atom(atom, b))
            assert [(list(b2.items()), s) for b2, s in got] == [(list(b2.items()), s) for b2, s in _join_before(ev, atom, b)]
            seen_free += bool(got)
            seen_repeated += len(set(a for a in args if a.startswith("?"))) < sum(a.startswith("?") for a in args)
    assert seen_free > 100 and seen_repeated > 50
