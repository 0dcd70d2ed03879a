"""Cheap static analyses: can the goal be reached even optimistically? (lifted, per predicate)"""

from __future__ import annotations

from afford.planner.logic import Atom, Formula, Not, atoms_of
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
