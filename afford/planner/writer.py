"""Printing the domain handed to the search.

Test predicates are rewritten so that a test over a placeholder holds without listing the
optimistic facts: ``(P a b)`` becomes ``(or (P a b) (placeholder-value a) (placeholder-value b))``.
This keeps the search problem linear, not quadratic, in the number of placeholders.

Under a negation (``(not (P a b))``, as in ``(UnsafeTraj ?t)``'s body) the same test is written
``(or (P a b) (not (real-value a)) (not (real-value b)))``, which the problem makes equivalent
(``real-value`` holds of exactly the values that are not placeholders): negated, it becomes
``(and (not (P a b)) (real-value a) (real-value b))``. Fast Downward's grounding explores only
positive conditions, so with ``(not (placeholder-value a))`` it grounded that axiom for every
placeholder trajectory and pose before throwing each instance away (Task 3, first search:
1029 relevant atoms, 622 with ``real-value``; the translated task is the same).
"""

from __future__ import annotations

import dataclasses

from afford.planner.domain import Domain, Param
from afford.planner.logic import And, Atom, Equals, Exists, Forall, Formula, Not, Or, to_pddl

PLACEHOLDER = "placeholder-value"
REAL = "real-value"  # the values that are not placeholders (printed only if the domain needs it)


def optimistic_tests(
    formula: Formula, tests: frozenset[str], *, positive: bool = True, guard: bool = True
) -> Formula:
    """``formula`` with each test atom true of placeholders (``positive``: not under a negation;
    ``guard``: negated tests with the ``real-value`` guard, else written as positive ones)."""
    if isinstance(formula, Atom):
        if formula.predicate in tests and formula.args:
            if positive or not guard:
                return Or((formula, *(Atom(PLACEHOLDER, (a,)) for a in formula.args)))
            return Or((formula, *(Not(Atom(REAL, (a,))) for a in formula.args)))
        return formula
    if isinstance(formula, Equals):
        return formula
    if isinstance(formula, Not):
        return Not(optimistic_tests(formula.body, tests, positive=not positive, guard=guard))
    if isinstance(formula, And | Or):
        return type(formula)(tuple(optimistic_tests(p, tests, positive=positive, guard=guard) for p in formula.parts))
    assert isinstance(formula, Exists | Forall)
    return type(formula)(formula.variables, optimistic_tests(formula.body, tests, positive=positive, guard=guard))


def search_domain(domain: Domain, tests: frozenset[str], *, guard: bool = True) -> Domain:
    """The domain as :func:`domain_text` prints it without costs (its preconditions and axiom
    bodies through :func:`optimistic_tests`): what a search over it means, for evaluating it
    in Python (:mod:`afford.planner.bounded`)."""
    actions = {name: dataclasses.replace(act, precondition=optimistic_tests(act.precondition, tests, guard=guard))
               for name, act in domain.actions.items()}  # fmt: skip
    axioms = {pred: [dataclasses.replace(ax, body=optimistic_tests(ax.body, tests, guard=guard)) for ax in axs]
              for pred, axs in domain.axioms.items()}  # fmt: skip
    return dataclasses.replace(domain, actions=actions, axioms=axioms)


def _params(params: tuple[Param, ...], typed: bool) -> str:
    return " ".join(n if not typed or t == "object" else f"{n} - {t}" for n, t in params)


def _cost_effect(act, costs: bool) -> list[str]:
    """``(increase (total-cost) ...)`` for the search (scaled to integers), or nothing."""
    from afford.planner.costs import COST_SCALE

    if not costs or act.cost is None:
        return []
    if act.cost.constant is not None:
        return [f"(increase (total-cost) {round(act.cost.constant * COST_SCALE)})"]
    fn = act.cost.function
    return [f"(increase (total-cost) {to_pddl(fn)})"]


def _cost_precondition(act, costs: bool) -> Formula | None:
    from afford.planner.costs import defined_predicate

    if not costs or act.cost is None or act.cost.function is None:
        return None
    return Atom(defined_predicate(act.cost.function.predicate), act.cost.function.args)


def domain_text(domain: Domain, tests: frozenset[str], *, costs: bool = False, guard: bool = True) -> str:
    """The domain for the search; with ``costs``, its action costs (``:action-costs``), each
    function-valued cost guarded by a static ``cost-defined-Fn`` precondition; ``guard=False``
    (a search without placeholders) leaves out the ``real-value`` guards, which would only add
    a fact per value."""
    from afford.planner.costs import defined_predicate

    typed = domain.typed
    reqs = set(domain.requirements) | {":strips", ":negative-preconditions", ":disjunctive-preconditions"}
    reqs.discard(":action-costs")
    if costs:
        reqs.add(":action-costs")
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
    preds += [f"({PLACEHOLDER} ?x)", f"({REAL} ?x)"]
    functions: dict[str, int] = {}
    if costs:
        for act in domain.actions.values():
            if act.cost is not None and act.cost.function is not None:
                functions[act.cost.function.predicate] = len(act.cost.function.args)
        for name, arity in functions.items():
            preds.append(f"({defined_predicate(name)} {' '.join(f'?x{i}' for i in range(arity))})".replace(" )", ")"))
    out.append(f"  (:predicates {' '.join(preds)})")
    if costs:
        decls = ["(total-cost) - number"] + [
            f"({name} {' '.join(f'?x{i}' for i in range(arity))})".replace(" )", ")") + " - number"
            for name, arity in functions.items()
        ]
        out.append(f"  (:functions {' '.join(decls)})")
    for name, axioms in domain.axioms.items():
        for ax in axioms:
            head = f"({name} {_params(ax.parameters, typed)})".replace(" )", ")")
            out.append(f"  (:derived {head} {to_pddl(optimistic_tests(ax.body, tests, guard=guard))})")
    for act in domain.actions.values():
        effects = [to_pddl(a) for a in act.add] + [f"(not {to_pddl(a)})" for a in act.delete]
        effects += _cost_effect(act, costs)
        pre = optimistic_tests(act.precondition, tests, guard=guard)
        # (named ``guard`` once, which overwrote the flag: the later actions' negated tests went
        # unguarded, the same meaning with more grounding)
        cost_guard = _cost_precondition(act, costs)
        if cost_guard is not None:
            pre = And((cost_guard, pre))
        out.append(
            f"  (:action {act.name} :parameters ({_params(act.parameters, typed)})\n"
            f"    :precondition {to_pddl(pre)}\n"
            f"    :effect (and {' '.join(effects)}))"
        )
    out.append(")")
    return "\n".join(out) + "\n"
