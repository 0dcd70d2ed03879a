"""PDDLStream's names, so that a user's ``run.py`` ports by changing its import lines.

Everything here is a thin layer over :func:`afford.planner.solve` and the adapters. What
afford does not implement is named, not silently dropped:

- honoured: ``max_time`` (a safety limit; ``math.inf`` allowed), ``max_iterations``,
  ``verbose``/``debug`` (log level), ``unit_costs`` (every action costs 1), ``planner`` when
  it names one of ``SEARCH_CONFIGS`` or ``optimal`` (a PDDLStream configuration name such as
  ``ff-astar`` means afford's default, the optimal A*), ``constraints=PlanConstraints(...)``
  with ``skeletons`` (and ``exact``) and ``max_cost``, ``stream_info`` entries that are a
  ``FunctionInfo(opt_fn=...)`` (the optimistic cost of a function on placeholders); the
  algorithms ``incremental``, ``focused``, ``adaptive`` and ``binding``;
- accepted and ignored (they tune PDDLStream's own search, which afford does not copy; afford's
  search is deterministic and optimal over what it sees): the other ``stream_info`` options,
  ``replan_actions``, ``success_cost``, ``max_memory``, ``initial_complexity``,
  ``complexity_step``, ``max_complexity``, ``max_skeletons``, ``search_sample_ratio``,
  ``max_planner_time``, ``unit_efforts``, ``max_effort``, ``effort_weight``, ``reorder``,
  ``visualize``, ``bind``, ``use_unique``, ``max_failures``, ``debug``, ``hierarchy``;
- refused with a :class:`PlannerError`: ``PlanConstraints(groups=...)`` and ``hint=True``, and
  any keyword PDDLStream does not have either.

The stream language: streams and tests with ``:fluents`` are called with ``fluents=`` the
state's facts of those predicates, as PDDLStream passes them (``('ontable', 'b2')``: the
predicate in lower case, then the values), in the state of the plan step that needs them; a
fluent test is called in every such state. Two limits remain (docs/pddlstream.md): a fluent
stream that fails in one state is not offered again in another, so a plan that must first change
the state (PDDLStream's fluent example at HEAD: pick b2 before b1) is not found; and a fluent
result that passed in one state is a real fact in all, so the search may propose it where the
plan check then refuses it (no wrong plan is returned; the solve may spend its budget).
"""

from __future__ import annotations

import argparse
import logging
import math
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, TextIO

from afford.planner.backend import SEARCH_CONFIGS
from afford.planner.errors import PlannerError
from afford.planner.problem import PDDLProblem
from afford.planner.sexpr import SList, parse_sexpr
from afford.planner.skeleton import WILD as WILD  # re-exported: PDDLStream imports it from here
from afford.planner.solution import Solution
from afford.planner.streams import StreamFn, from_list_fn

log = logging.getLogger("afford.planner")

# -- the s-expression builders of pddlstream.language.constants ------------------------------
TOTAL_COST = "total-cost"
INF = math.inf


def And(*expressions) -> tuple:  # noqa: N802 - PDDLStream's spelling
    return ("and", *expressions)


def Or(*expressions) -> tuple:  # noqa: N802
    return ("or", *expressions)


def Not(expression) -> tuple:  # noqa: N802
    return ("not", expression)


def Imply(expression1, expression2) -> tuple:  # noqa: N802
    return ("imply", expression1, expression2)


def Equal(expression1, expression2) -> tuple:  # noqa: N802
    return ("=", expression1, expression2)


def Exists(args, expression) -> tuple:  # noqa: N802
    return ("exists", tuple(args), expression)


def ForAll(args, expression) -> tuple:  # noqa: N802
    return ("forall", tuple(args), expression)


def Output(*args) -> tuple:  # noqa: N802
    """A stream's output tuple, as PDDLStream's generators yield them."""
    return tuple(args)


def get_cost_scale() -> float:
    """The factor costs are multiplied by (then rounded) for Fast Downward's integer costs."""
    from afford.planner.costs import COST_SCALE

    return float(COST_SCALE)


# -- stream adapters that PDDLStream has and afford's core does not ---------------------------
def from_constant(constant: Sequence[Any]) -> StreamFn:
    """A stream whose one output tuple is ``constant`` whatever its inputs."""
    outputs = tuple(constant)
    return from_list_fn(lambda *args: [outputs])


def universe_test(*args: Any, **kwargs: Any) -> bool:
    """A test that always holds (wrap it: ``from_test(universe_test)``, as in PDDLStream; a
    ``:fluents`` test is also passed ``fluents=``)."""
    return True


def empty_test(*args: Any, **kwargs: Any) -> bool:
    """A test that never holds (wrap it: ``from_test(empty_test)``)."""
    return False


# -- stream information (PDDLStream's search tuning; accepted, not used) ----------------------
class StreamInfo:
    """Accepted for compatibility (any of PDDLStream's keywords); afford's algorithms do not
    read it. The keywords are kept, read-only, in ``options``."""

    __slots__ = ("options",)

    def __init__(self, **options: Any):
        object.__setattr__(self, "options", MappingProxyType(dict(options)))

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError(f"{type(self).__name__} is read-only")

    def __repr__(self) -> str:
        return f"{type(self).__name__}({', '.join(f'{k}={v!r}' for k, v in self.options.items())})"


class FunctionInfo(StreamInfo):
    """A ``(:function ...)``'s information; afford reads ``opt_fn`` (its optimistic value on
    placeholder arguments, which are passed as None; default 0) and ignores the rest."""

    __slots__ = ()


def never_defer(*args, **kwargs) -> bool:
    return False


def defer_unique(result, *args, **kwargs) -> bool:
    return True


def defer_shared(result, *args, **kwargs) -> bool:
    return True


def get_defer_all_unbound(inputs: str = "") -> Callable[..., bool]:
    return lambda *args, **kwargs: True


def get_defer_any_unbound(inputs: str = "") -> Callable[..., bool]:
    return lambda *args, **kwargs: True


# -- plan constraints ------------------------------------------------------------------------
@dataclass(frozen=True)
class PlanConstraints:
    """PDDLStream's constraints: ``skeletons`` (a list of skeletons, each a list of
    ``(action, [args])`` with :data:`WILD`, ``?variables`` or values; see
    :mod:`afford.planner.skeleton`), ``exact`` and ``max_cost`` are honoured."""

    skeletons: Any = None
    groups: Any = None
    exact: bool = True
    hint: bool = False
    max_cost: float = math.inf

    @property
    def empty(self) -> bool:
        return not self.skeletons and self.max_cost == math.inf


# -- solving ---------------------------------------------------------------------------------
IGNORED_KEYWORDS = frozenset({
    "stream_info", "replan_actions", "success_cost", "max_memory",
    "initial_complexity", "complexity_step", "max_complexity", "max_skeletons",
    "search_sample_ratio", "max_planner_time", "unit_efforts", "max_effort", "effort_weight",
    "reorder", "visualize", "bind", "use_unique", "max_failures", "debug", "hierarchy",
})  # fmt: skip
UNBUILT_ALGORITHMS: tuple[str, ...] = ()
# PDDLStream's names of Fast Downward configurations; afford uses its own default for them
PDDLSTREAM_PLANNERS = frozenset({
    "ff-astar", "ff-astar1", "ff-astar2", "ff-wastar1", "ff-wastar2", "ff-wastar3", "ff-wastar4",
    "ff-wastar5", "ff-eager", "ff-eager-pref", "ff-lazy", "ff-ehc", "goal-lazy", "dijkstra",
    "max-astar", "lmcut-astar", "cea-lazy", "cg-lazy", "add-random-lazy", "ff-eager-tiebreak",
    "ff-lazy-tiebreak",
})  # fmt: skip


PDDLSTREAM_OPTIMAL = frozenset({"dijkstra", "max-astar", "lmcut-astar"})  # optimal in PDDLStream too


def search_planner(name: str, default: str) -> str:
    """afford's search configuration for ``planner``: itself, or the default for a PDDLStream
    configuration name (logged); anything else is left to the backend to reject."""
    if name in PDDLSTREAM_OPTIMAL:
        return "optimal"
    if name in PDDLSTREAM_PLANNERS and name not in SEARCH_CONFIGS:
        log.debug("planner=%r is PDDLStream's; afford searches with %r", name, default)
        return default
    return name


def pddlstream_keywords(kwargs: dict[str, Any]) -> None:
    """Check PDDLStream's extra keywords of ``solve``; raise for what cannot be honoured."""
    for key, value in kwargs.items():
        if key == "constraints":
            if value is not None and (getattr(value, "groups", None) or getattr(value, "hint", False)):
                raise PlannerError("PlanConstraints(groups=..., hint=True) are not supported by afford.planner "
                                   "(skeletons, exact and max_cost are)")  # fmt: skip
        elif key in IGNORED_KEYWORDS:
            log.debug("solve(%s=...): accepted for PDDLStream compatibility and ignored", key)
        else:
            raise PlannerError(f"solve() got an unknown keyword {key!r}")


def check_algorithm(algorithm: str) -> None:
    if algorithm in UNBUILT_ALGORITHMS:
        raise PlannerError(
            f"algorithm {algorithm!r} is not built in afford.planner yet; use 'focused' (optimistic) "
            "or 'incremental'"
        )


def solve_incremental(problem: PDDLProblem, **kwargs) -> Solution:
    from afford.planner.solve import solve

    return solve(problem, "incremental", **kwargs)


def solve_focused(problem: PDDLProblem, **kwargs) -> Solution:
    from afford.planner.solve import solve

    return solve(problem, "focused", **kwargs)


def solve_adaptive(problem: PDDLProblem, **kwargs) -> Solution:
    from afford.planner.solve import solve

    return solve(problem, "adaptive", **kwargs)


def solve_binding(problem: PDDLProblem, **kwargs) -> Solution:
    from afford.planner.solve import solve

    return solve(problem, "binding", **kwargs)


def solve_from_pddl(domain_pddl: str, problem_pddl: str, **kwargs) -> tuple[list | None, float]:
    """A plain PDDL problem (no streams): ``(plan, cost)`` as PDDLStream returns them, with
    ``plan`` a list of ``Action(name, args)`` over object names."""
    from afford.planner.solve import solve

    init, goal = _read_problem(problem_pddl)
    problem = PDDLProblem(domain_pddl, {}, None, {}, init, goal)
    solution = solve(problem, "incremental", **kwargs)
    return solution.plan, solution.cost


def _read_problem(text: str) -> tuple[list[tuple], tuple]:
    tree = parse_sexpr(text, "problem.pddl")
    init: list[tuple] = []
    goal: tuple = ("and",)
    for section in tree[2:]:
        if isinstance(section, SList) and section and section[0] == ":init":
            for fact in section[1:]:
                if isinstance(fact, SList) and fact and fact[0] == "=":
                    if len(fact) != 3 or not isinstance(fact[1], SList):
                        raise PlannerError(f"problem.pddl: expected (= (function args...) number), got {fact!r}")
                    try:
                        value = float(fact[2])
                    except ValueError:
                        raise PlannerError(f"problem.pddl: {fact!r} does not give a number") from None
                    init.append(("=", _tuple(fact[1]), value))
                    continue
                init.append(_tuple(fact))
        elif isinstance(section, SList) and section and section[0] == ":goal":
            goal = _tuple(section[1])
        elif isinstance(section, SList) and section and section[0] == ":metric":
            if [str(x) for x in section[1:2]] != ["minimize"]:
                raise PlannerError("problem.pddl: only (:metric minimize (total-cost)) is supported")
    return init, goal


def _tuple(node) -> Any:
    if isinstance(node, SList):
        return tuple(_tuple(x) for x in node)
    return str(node)


def print_solution(solution: Solution | tuple | None, file: TextIO | None = None) -> None:
    """PDDLStream's summary of a solution: each step, then the length and cost."""
    out = file or sys.stdout
    plan, cost = (solution[0], solution[1]) if solution is not None else (None, math.inf)
    if plan is None:
        out.write(f"Solved: False\nCost: {cost}\n")
        return
    out.write(f"Solved: True\nCost: {cost:.3f}\nLength: {len(plan)}\n")
    for i, action in enumerate(plan, 1):
        name, args = action if isinstance(action, tuple) else (action.name, action.args)
        out.write(f"{i:2}) {name} {' '.join(map(str, args))}\n")


def create_parser(default_algorithm: str = "adaptive") -> argparse.ArgumentParser:
    """The command-line parser PDDLStream's examples start from: ``-a/--algorithm`` (one of
    afford's algorithms, ``adaptive`` by default as in PDDLStream) and ``-u/--unit`` (unit costs),
    and nothing else, so that an example can add its own ``-t``, ``-c``, ... as it does there."""
    from afford.planner.solve import ALGORITHMS

    parser = argparse.ArgumentParser()
    parser.add_argument("-a", "--algorithm", default=default_algorithm, choices=ALGORITHMS,
                        help="the algorithm to solve with")  # fmt: skip
    parser.add_argument("-u", "--unit", action="store_true", help="unit costs")
    return parser
