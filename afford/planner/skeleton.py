"""Skeleton constraints (PDDLStream's ``PlanConstraints(skeletons=..., exact=...)``), compiled
into the domain the search sees.

A skeleton is a list of steps ``(action, [arg, ...])``. Each argument is:

- :data:`WILD` (``"*"``): any value;
- a string starting with ``?``: a skeleton variable; every step naming it takes the same value;
- anything else: that Python value (or a domain constant).

Step *i* of skeleton *k* becomes a copy ``ACTION__skK_I`` of its action that needs the counter
fact ``(sk-at-K-I)`` and moves it to ``(sk-at-K-I+1)``; a variable's first step records its value
in ``(sk-var-K-NAME ?x)``, later steps require it; a value is a static fact
``(sk-arg-K-I-J value)``. The goal also asks for the end of one skeleton. With ``exact`` the
original actions are left out, so a plan is exactly a skeleton; without it they stay, and the
skeleton's steps must appear in order among others. Plans map the copies back to their action.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import Any

from afford.planner.domain import ActionSchema, Domain, Predicate
from afford.planner.errors import PlannerError
from afford.planner.logic import And, Atom, Fact
from afford.planner.values import ValueTable

WILD = "*"
_COPY = re.compile(r"^(?P<name>.+)__sk\d+_\d+$")


@dataclass(frozen=True)
class SkeletonStep:
    action: str
    args: tuple[Any, ...]


@dataclass(frozen=True)
class Skeletons:
    """Checked skeletons, ready to be compiled."""

    skeletons: tuple[tuple[SkeletonStep, ...], ...]
    exact: bool = True

    @staticmethod
    def from_constraints(skeletons: Sequence, exact: bool, domain: Domain) -> Skeletons:
        checked = []
        for k, skeleton in enumerate(skeletons):
            steps = []
            for i, step in enumerate(skeleton):
                if not isinstance(step, tuple | list) or len(step) != 2:
                    raise PlannerError(f"skeleton {k} step {i}: expected (action, [args...]), got {step!r:.80}")
                name, args = step
                schema = domain.actions.get(str(name).lower())
                if schema is None:
                    raise PlannerError(f"skeleton {k} step {i}: unknown action {name!r}")
                if len(args) != len(schema.parameters):
                    raise PlannerError(f"skeleton {k} step {i}: {schema.display} takes "
                                       f"{len(schema.parameters)} argument(s), given {len(args)}")  # fmt: skip
                steps.append(SkeletonStep(schema.name, tuple(args)))
            checked.append(tuple(steps))
        return Skeletons(tuple(checked), exact)

    # -- the search's domain -------------------------------------------------------------
    def compile_domain(self, domain: Domain) -> Domain:
        predicates = dict(domain.predicates)
        actions: dict[str, ActionSchema] = {} if self.exact else dict(domain.actions)
        for k, skeleton in enumerate(self.skeletons):
            seen: set[str] = set()
            for i in range(len(skeleton) + 1):
                predicates[_at(k, i)] = Predicate(_at(k, i), (), _at(k, i))
            for i, step in enumerate(skeleton):
                schema = domain.actions[step.action]
                pre: list = [Atom(_at(k, i), ()), schema.precondition]
                add = [Atom(_at(k, i + 1), ())]
                for j, ((param, _), arg) in enumerate(zip(schema.parameters, step.args, strict=True)):
                    if isinstance(arg, str) and arg == WILD:
                        continue
                    if isinstance(arg, str) and arg.startswith("?"):
                        var = _var(k, arg)
                        predicates[var] = Predicate(var, (("?x", "object"),), var)
                        (pre if arg in seen else add).append(Atom(var, (param,)))
                        seen.add(arg)
                    else:
                        fixed = _arg(k, i, j)
                        predicates[fixed] = Predicate(fixed, (("?x", "object"),), fixed)
                        pre.append(Atom(fixed, (param,)))
                name = f"{schema.name}__sk{k}_{i}"
                actions[name] = replace(schema, name=name, precondition=And(tuple(pre)),
                                        add=(*schema.add, *add), delete=(*schema.delete, Atom(_at(k, i), ())))  # fmt: skip
        return replace(domain, predicates=predicates, actions=actions)

    def init_facts(self, table: ValueTable, objects: set[str]) -> list[Fact]:
        facts = [Fact(_at(k, 0), ()) for k in range(len(self.skeletons))]
        for k, skeleton in enumerate(self.skeletons):
            for i, step in enumerate(skeleton):
                for j, arg in enumerate(step.args):
                    if isinstance(arg, str) and (arg == WILD or arg.startswith("?")):
                        continue
                    name = table.name_of(arg)
                    if name in objects or name in table.constants:
                        facts.append(Fact(_arg(k, i, j), (name,)))
        return facts

    def goal_part(self) -> str:
        ends = [f"({_at(k, len(s))})" for k, s in enumerate(self.skeletons)]
        return ends[0] if len(ends) == 1 else f"(or {' '.join(ends)})"


def original_action(name: str) -> str:
    """The action a skeleton copy stands for (``move__sk0_2`` -> ``move``)."""
    match = _COPY.match(name)
    return match.group("name") if match else name


def _at(k: int, i: int) -> str:
    return f"sk-at-{k}-{i}"


def _var(k: int, var: str) -> str:
    return f"sk-var-{k}-{re.sub(r'[^a-z0-9-]', '-', var.lower().lstrip('?'))}"


def _arg(k: int, i: int, j: int) -> str:
    return f"sk-arg-{k}-{i}-{j}"
