"""An independent plan checker: a small STRIPS/ADL interpreter that shares no code with
``afford.planner`` (its own s-expression reader, formulas evaluated directly on tuples).

Facts are tuples ``(predicate, value, ...)`` of plain Python values (numpy arrays are compared
by their rounded contents). Facts that streams certify are decided by ``oracle(predicate,
args) -> bool``, written by each test from its own geometry; everything else comes from the
initial facts and the plan's effects. ``costs(name, args)`` gives each function's value.
"""

from __future__ import annotations

import heapq
import itertools
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np


def key(value: Any) -> Any:
    if isinstance(value, np.ndarray):
        return ("array", tuple(np.round(value.astype(float), 9).tolist()))
    if isinstance(value, float):
        return round(value, 9)
    if isinstance(value, str):
        return value.lower()
    if isinstance(value, tuple):
        return tuple(key(v) for v in value)
    if isinstance(value, list):  # e.g. a trajectory of configurations
        return ("list", tuple(key(v) for v in value))
    return value


def read(text: str) -> list:
    tokens = text.replace("(", " ( ").replace(")", " ) ").split()
    stack: list[list] = [[]]
    for tok in tokens:
        if tok == "(":
            stack.append([])
        elif tok == ")":
            done = stack.pop()
            stack[-1].append(done)
        else:
            stack[-1].append(tok.lower())
    return stack[0][0]


def _strip_comments(text: str) -> str:
    return "\n".join(line.split(";", 1)[0] for line in text.splitlines())


@dataclass
class Schema:
    name: str
    params: list[str]
    pre: Any
    effect: Any


class Replayer:
    def __init__(self, domain_pddl: str, *, oracle: Callable[[str, tuple], bool] | None = None,
                 oracle_predicates: Iterable[str] = (), costs: Callable[[str, tuple], float] | None = None,
                 constants: dict[str, Any] | None = None):
        tree = read(_strip_comments(domain_pddl))
        self.actions: dict[str, Schema] = {}
        self.derived: dict[str, list[tuple[list[str], Any]]] = {}
        for sec in tree[2:]:
            if sec[0] == ":action":
                fields = dict(zip(sec[2::2], sec[3::2], strict=True))
                params = [p for p in fields.get(":parameters", []) if p.startswith("?")]
                self.actions[sec[1]] = Schema(sec[1], params, fields.get(":precondition", ["and"]),
                                              fields.get(":effect", ["and"]))
            elif sec[0] == ":derived":
                head = sec[1]
                self.derived.setdefault(head[0], []).append(([p for p in head[1:] if p.startswith("?")], sec[2]))
        self.oracle = oracle
        self.oracle_predicates = {p.lower() for p in oracle_predicates}
        self.costs = costs
        self.constants = {k.lower(): v for k, v in (constants or {}).items()}

    # -- evaluation ----------------------------------------------------------------------
    def _term(self, t: str, b: dict) -> Any:
        if t.startswith("?"):
            return b[t]
        return self.constants.get(t, t)

    def holds(self, f: Any, b: dict, state: set, universe: list) -> bool:
        head = f[0] if f else "and"
        if head == "and":
            return all(self.holds(p, b, state, universe) for p in f[1:])
        if head == "or":
            return any(self.holds(p, b, state, universe) for p in f[1:])
        if head == "not":
            return not self.holds(f[1], b, state, universe)
        if head == "imply":
            return not self.holds(f[1], b, state, universe) or self.holds(f[2], b, state, universe)
        if head == "=":
            return key(self._term(f[1], b)) == key(self._term(f[2], b))
        if head in ("exists", "forall"):
            variables = [v for v in f[1] if v.startswith("?")]
            combos = itertools.product(universe, repeat=len(variables))
            test = (self.holds(f[2], {**b, **dict(zip(variables, c, strict=True))}, state, universe) for c in combos)
            return any(test) if head == "exists" else all(test)
        args = tuple(self._term(t, b) for t in f[1:])
        return self.atom(head, args, state, universe)

    def atom(self, pred: str, args: tuple, state: set, universe: list) -> bool:
        if pred in self.derived:
            return any(self.holds(body, dict(zip(params, args, strict=True)), state, universe)
                       for params, body in self.derived[pred])  # fmt: skip
        if (pred, *map(key, args)) in state:
            return True
        if pred in self.oracle_predicates and self.oracle is not None:
            return bool(self.oracle(pred, args))
        return False

    def _effects(self, e: Any, b: dict, add: list, delete: list, cost: list) -> None:
        head = e[0] if e else "and"
        if head == "and":
            for part in e[1:]:
                self._effects(part, b, add, delete, cost)
        elif head == "not":
            delete.append((e[1][0], *(key(self._term(t, b)) for t in e[1][1:])))
        elif head == "increase":
            amount = e[2]
            if isinstance(amount, str):
                cost.append(float(amount))
            else:
                assert self.costs is not None, "a function cost needs costs="
                cost.append(float(self.costs(amount[0], tuple(self._term(t, b) for t in amount[1:]))))
        else:
            add.append((e[0], *(key(self._term(t, b)) for t in e[1:])))

    def goal_holds(self, goal: tuple, state: set, universe: list) -> bool:
        """A goal in PDDLStream's tuple form, with Python values as arguments."""
        head = goal[0].lower()
        if head == "and":
            return all(self.goal_holds(g, state, universe) for g in goal[1:])
        if head == "or":
            return any(self.goal_holds(g, state, universe) for g in goal[1:])
        if head == "not":
            return not self.goal_holds(goal[1], state, universe)
        return self.atom(head, tuple(goal[1:]), state, universe)

    # -- replay --------------------------------------------------------------------------
    def replay(self, init: Iterable[tuple], plan: Iterable, goal: Any, *, universe: Iterable = ()) -> float:
        """Apply ``plan`` (steps with ``.name``/``.args`` or ``(name, args)``) to ``init``;
        assert every precondition and the goal; return the plan's cost (0 per step without a
        cost effect; the number of steps if no action has one)."""
        state = {(f[0].lower(), *map(key, f[1:])) for f in init if f[0] != "="}
        values = list(universe) + [v for f in init if f[0] != "=" for v in f[1:]]
        total, any_cost = 0.0, False
        for i, step in enumerate(plan):
            name, args = (step.name, step.args) if hasattr(step, "name") else step
            values += list(args)
            schema = self.actions[name.lower()]
            b = dict(zip(schema.params, args, strict=True))
            uni = _unique(values)
            assert self.holds(schema.pre, b, state, uni), f"step {i} {name} {args!r:.120}: precondition false"
            add, delete, cost = [], [], []
            self._effects(schema.effect, b, add, delete, cost)
            state = (state - set(delete)) | set(add)
            total += sum(cost)
            any_cost = any_cost or bool(cost)
        assert self.goal_holds(goal, state, _unique(values)), "goal not reached"
        return total if any_cost else float(len(list(plan)))


def _unique(values: list) -> list:
    seen, out = set(), []
    for v in values:
        k = key(v)
        if k not in seen:
            seen.add(k)
            out.append(v)
    return out


def cheapest_cost(successors: Callable[[Any], Iterable[tuple[float, Any]]], start: Any,
                  is_goal: Callable[[Any], bool]) -> float:
    """Uniform-cost search over hashable states (the independent optimum of a small problem)."""
    counter = itertools.count()
    frontier = [(0.0, next(counter), start)]
    best = {start: 0.0}
    while frontier:
        g, _, s = heapq.heappop(frontier)
        if is_goal(s):
            return g
        if g > best.get(s, float("inf")):
            continue
        for c, t in successors(s):
            if g + c < best.get(t, float("inf")):
                best[t] = g + c
                heapq.heappush(frontier, (g + c, next(counter), t))
    return float("inf")
