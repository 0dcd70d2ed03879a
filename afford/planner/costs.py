"""Action costs: ``(increase (total-cost) N)`` and ``(increase (total-cost) (Fn ?x ...))``.

A function's value on real values comes from an ``=`` init fact (PDDLStream's ``Equal``) or
from its Python function (a ``(:function (Fn ?x ...) domain)`` in stream.pddl, called once per
argument tuple and cached). On a placeholder (an optimistic stream output of the focused
algorithms) the value is unknown: it is the function's ``FunctionInfo(opt_fn=...)`` on the
real arguments it has (placeholders passed as None), or else 0, a lower bound, so that an
optimal search never skips a plan because of a guessed cost.

Fast Downward wants integer costs: every value is multiplied by :data:`COST_SCALE` and rounded.
An action whose cost function has no value on its arguments (the function returned None, or no
``=`` fact gives it) cannot be used: the search sees a static ``cost-defined-Fn`` precondition.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from afford.planner.errors import StreamOutputError
from afford.planner.evaluate import Evaluator, FactIndex
from afford.planner.logic import And, Fact
from afford.planner.problem import Task
from afford.planner.solution import Stats, StreamStats

log = logging.getLogger("afford.planner")

COST_SCALE = 1000  # Fast Downward's costs are integers: 1.0 is searched as 1000
DEFINED = "cost-defined-"


def defined_predicate(function: str) -> str:
    return DEFINED + function


@dataclass
class CostModel:
    """What each ground action costs, on real values and optimistically on placeholders."""

    task: Task
    unit_costs: bool = False
    opt_fns: Mapping[str, Callable[..., Any]] = field(default_factory=dict)
    stats: Stats | None = None
    _values: dict[tuple[str, tuple[str, ...]], float | None] = field(default_factory=dict)

    @property
    def active(self) -> bool:
        """Costs reach the search (the domain has cost effects and ``unit_costs`` is off)."""
        return not self.unit_costs and self.task.domain.has_costs

    @property
    def functions(self) -> tuple[str, ...]:
        """The functions the actions' costs use."""
        names = {a.cost.function.predicate for a in self.task.domain.actions.values()
                 if a.cost is not None and a.cost.function is not None}  # fmt: skip
        return tuple(sorted(names))

    # -- values --------------------------------------------------------------------------
    def value(self, function: str, args: tuple[str, ...]) -> float | None:
        """The function's value on named arguments (real or placeholder); None if undefined."""
        key = (function, args)
        if key in self.task.function_values:
            return self.task.function_values[key]
        if key in self._values:
            return self._values[key]
        table = self.task.table
        if any(table.is_placeholder(a) for a in args):
            opt = self.opt_fns.get(function)
            if opt is None:
                return 0.0
            values = [None if table.is_placeholder(a) else table.value_of(a) for a in args]
            return self._checked(function, args, opt(*values))
        fn = self.task.function_fns.get(function)
        if fn is None:
            return None  # a domain-declared function with no = fact here
        t0 = time.monotonic()
        raw = fn(*(table.value_of(a) for a in args))
        if self.stats is not None:
            st = self.stats.streams.setdefault(function, StreamStats())
            st.calls += 1
            st.successes += raw is not None and raw is not False
            st.time += time.monotonic() - t0
            self.stats.sampling_time += time.monotonic() - t0
        value = self._checked(function, args, raw)
        self._values[key] = value
        return value

    def _checked(self, function: str, args: tuple[str, ...], raw: Any) -> float | None:
        if raw is None or raw is False:
            return None
        if isinstance(raw, bool) or not isinstance(raw, int | float) or math.isnan(raw):
            raise StreamOutputError(f"function {function!r} must return a number or None, not {raw!r:.80}")
        if raw < 0:
            raise StreamOutputError(f"function {function!r} returned {raw} on {args}: costs must be >= 0")
        return float(raw)

    def action_cost(self, name: str, args: tuple[str, ...]) -> float | None:
        """The cost of one ground action (None if its cost function is undefined there)."""
        schema = self.task.domain.actions[name]
        if self.unit_costs:
            return 1.0
        if schema.cost is None:
            return 0.0
        if schema.cost.constant is not None:
            return schema.cost.constant
        fn = schema.cost.function
        assert fn is not None
        binding = schema.bind(args)
        return self.value(fn.predicate, tuple(binding.get(x, x) for x in fn.args))

    def plan_cost(self, plan: Iterable[tuple[str, tuple[str, ...]]]) -> float:
        if not self.task.domain.has_costs or self.unit_costs:
            return float(len(list(plan)))
        total = 0.0
        for name, args in plan:
            cost = self.action_cost(name, args)
            total += math.inf if cost is None else cost
        return total

    # -- what the search sees ------------------------------------------------------------
    def init_lines(self, facts: Iterable[Fact], objects: set[str]) -> list[str]:
        """``(= (fn a b) N)`` and ``(cost-defined-fn a b)`` for every argument tuple the
        functions' domains give over ``facts`` (or an ``=`` fact gives) among ``objects``."""
        if not self.active:
            return []
        lines = ["(= (total-cost) 0)"]
        index: FactIndex | None = None
        for name in self.functions:
            tuples: dict[tuple[str, ...], None] = {}
            for (fname, args) in self.task.function_values:
                if fname == name and all(a in objects for a in args):
                    tuples[args] = None
            spec = self.task.functions.get(name)
            if spec is not None:
                if index is None:
                    index = FactIndex(facts)
                ev = Evaluator(self.task.domain, [index], self.task.object_types)
                for binding, _ in ev.solutions(And(spec.domain)):
                    args = tuple(binding[p] for p in spec.params)
                    if all(a in objects for a in args):
                        tuples[args] = None
            for args in tuples:
                value = self.value(name, args)
                if value is None:
                    continue
                ground = " ".join((name, *args))
                lines.append(f"(= ({ground}) {round(value * COST_SCALE)})")
                lines.append(f"({defined_predicate(name)} {' '.join(args)})")
        return lines
