"""Printing the domain handed to the search.

Test predicates are rewritten so that a test over a placeholder holds without listing the
optimistic facts: ``(P a b)`` becomes ``(or (P a b) (placeholder-value a) (placeholder-value b))``.
This keeps the search problem linear, not quadratic, in the number of placeholders.
"""

from __future__ import annotations

from afford.planner.domain import Domain, Param
from afford.planner.logic import And, Atom, Equals, Exists, Forall, Formula, Not, Or, to_pddl

PLACEHOLDER = "placeholder-value"


def optimistic_tests(formula: Formula, tests: frozenset[str]) -> Formula:
    if isinstance(formula, Atom):
        if formula.predicate in tests and formula.args:
            return Or((formula, *(Atom(PLACEHOLDER, (a,)) for a in formula.args)))
        return formula
    if isinstance(formula, Equals):
        return formula
    if isinstance(formula, Not):
        return Not(optimistic_tests(formula.body, tests))
    if isinstance(formula, And | Or):
        return type(formula)(tuple(optimistic_tests(p, tests) for p in formula.parts))
    assert isinstance(formula, Exists | Forall)
    return type(formula)(formula.variables, optimistic_tests(formula.body, tests))


def _params(params: tuple[Param, ...], typed: bool) -> str:
    return " ".join(n if not typed or t == "object" else f"{n} - {t}" for n, t in params)


def domain_text(domain: Domain, tests: frozenset[str]) -> str:
    typed = domain.typed
    reqs = set(domain.requirements) | {":strips", ":negative-preconditions", ":disjunctive-preconditions"}
    if domain.axioms:
        reqs.add(":derived-predicates")
    if typed:
        reqs.add(":typing")
    out = [f"(define (domain {domain.name})", f"  (:requirements {' '.join(sorted(reqs))})"]
    if typed:
        types = [f"{t} - {p}" for t, p in domain.types.items() if p is not None]
        out.append(f"  (:types {' '.join(types)})")
    if domain.constants:
        consts = " ".join(c if not typed else f"{c} - {t}" for c, t in domain.constants.items())
        out.append(f"  (:constants {consts})")
    preds = [f"({p.name} {_params(p.params, typed)})".replace(" )", ")") for p in domain.predicates.values()]
    preds.append(f"({PLACEHOLDER} ?x)")
    out.append(f"  (:predicates {' '.join(preds)})")
    for name, axioms in domain.axioms.items():
        for ax in axioms:
            head = f"({name} {_params(ax.parameters, typed)})".replace(" )", ")")
            out.append(f"  (:derived {head} {to_pddl(optimistic_tests(ax.body, tests))})")
    for act in domain.actions.values():
        effects = [to_pddl(a) for a in act.add] + [f"(not {to_pddl(a)})" for a in act.delete]
        out.append(
            f"  (:action {act.name} :parameters ({_params(act.parameters, typed)})\n"
            f"    :precondition {to_pddl(optimistic_tests(act.precondition, tests))}\n"
            f"    :effect (and {' '.join(effects)}))"
        )
    out.append(")")
    return "\n".join(out) + "\n"
