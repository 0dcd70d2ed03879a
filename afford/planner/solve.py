"""``solve``: the one entry point."""

from __future__ import annotations

import logging
import math
import time
from typing import Any

import numpy as np

from afford.planner.algorithms import results_in_state, run_algorithm
from afford.planner.analysis import unreachable_goal_facts
from afford.planner.backend import OPTIMAL, SEARCH_CONFIGS, FastDownward, SearchBackend
from afford.planner.compat import check_algorithm, pddlstream_keywords, search_planner
from afford.planner.compilation import SearchCompiler
from afford.planner.costs import COST_SCALE, CostModel
from afford.planner.engine import Budget, Engine
from afford.planner.errors import PlannerError
from afford.planner.optimize import optimize
from afford.planner.problem import PDDLProblem, compile_problem
from afford.planner.skeleton import Skeletons
from afford.planner.solution import Action, Solution, Stats, Status

log = logging.getLogger("afford.planner")

ALGORITHMS = ("incremental", "focused", "adaptive", "binding")
AUTO = "auto"
GREEDY = "lazy-greedy-ff-lm"
OPTIMAL_NAMES = (OPTIMAL, "astar-blind", "astar-lmcut", "astar-hmax")


def default_planner(algorithm: str, costs: bool) -> str:
    """``planner="auto"``: optimal A* where costs reach the search or the plan is searched over
    real values only (incremental); else the greedy search, whose plan is then made optimal
    over the sampled values by one bounded A* search (:mod:`afford.planner.optimize`). Optimal
    optimistic plans were measured to need more iterations (the afford-toy mid-air problem:
    8 searches instead of 3)."""
    return OPTIMAL if costs or algorithm == "incremental" else GREEDY


def solve(
    problem: PDDLProblem,
    algorithm: str = "focused",
    *,
    max_time: float = 60.0,
    success_cost: float = math.inf,
    unit_costs: bool = False,
    planner: str = AUTO,
    max_iterations: int | None = None,
    max_search_calls: int | None = None,
    max_stream_calls: int | None = None,
    verbose: bool = False,
    rng: np.random.Generator | None = None,
    backend: SearchBackend | None = None,
    **pddlstream_options: Any,
) -> Solution:
    """Solve a :class:`PDDLProblem`; never raises for 'no plan' (see ``Solution.stats.status``).

    Raises :class:`PlannerError` subclasses for problems the caller must fix (malformed PDDL,
    unbound streams, bad facts, a stream producing the wrong number of outputs).

    The budget is counted in planner work, so a problem and its streams' seed give the same
    plan and the same ``stats`` counters on a quiet or a loaded machine:

    - ``max_search_calls``: Fast Downward calls. Each one is a translation plus a search, the
      unit planning time is spent in, and the one every algorithm iterates on;
    - ``max_stream_calls``: calls of the stream functions, summed over streams (sampling work,
      which can dominate when samplers reject many candidates);
    - ``max_iterations``: the algorithm's outer iterations.

    Running out of any of these ends with ``Status.BUDGET_EXHAUSTED`` (``ITERATION_LIMIT`` for
    iterations). ``max_time`` (seconds, may be ``math.inf``) is only a hard safety limit and
    ends with ``Status.TIMEOUT``; a Fast Downward call that hits it also ends the solve with
    TIMEOUT, never as "no plan", so whatever finishes inside ``max_time`` is independent of it.

    The search is deterministic; ``rng`` is accepted for API symmetry and is not drawn from
    (streams own their randomness). ``planner="optimal"`` is A* (lmcut, or hmax on domains
    with derived predicates): plans optimal over the values the search sees, by length, or by
    cost where the domain has ``(increase (total-cost) ...)`` effects and ``unit_costs`` is
    False (``Solution.cost`` is the plan's cost, else its length). ``planner="auto"`` (the
    default, and what PDDLStream's configuration names mean) is ``optimal`` when costs reach
    the search and for ``incremental``; else the greedy ``lazy-greedy-ff-lm``, whose verified
    plan one more A* search over the real facts makes optimal over the sampled values. An
    explicit afford configuration name is used as it is. ``success_cost`` only documents intent.

    PDDLStream's other keywords (``stream_info``, ``constraints``, ``max_planner_time``, ...)
    are accepted: see :mod:`afford.planner.compat` for which are honoured and which ignored;
    an unknown keyword raises.
    """
    del rng, success_cost
    constraints = pddlstream_options.get("constraints")
    stream_info = pddlstream_options.get("stream_info") or {}
    pddlstream_keywords(pddlstream_options)
    if pddlstream_options.get("debug"):
        verbose = True
    if max_iterations is not None and not math.isfinite(max_iterations):
        max_iterations = None
    check_algorithm(algorithm)
    if algorithm not in ALGORITHMS:
        raise PlannerError(f"unknown algorithm {algorithm!r}; choose one of {', '.join(ALGORITHMS)}")
    start = time.monotonic()
    task = compile_problem(problem)
    stats = Stats(algorithm=algorithm)
    opt_fns = {str(k).lower(): info.options["opt_fn"] for k, info in dict(stream_info).items()
               if getattr(info, "options", {}).get("opt_fn") is not None}  # fmt: skip
    costs = CostModel(task, unit_costs=unit_costs, opt_fns=opt_fns, stats=stats)
    compiler = SearchCompiler(costs, skeletons_of(constraints, task), task.table)
    max_cost = getattr(constraints, "max_cost", math.inf) if constraints is not None else math.inf
    polish = False
    if backend is None:
        auto = default_planner(algorithm, costs.active)
        name = auto if planner == AUTO else search_planner(planner, auto)
        bound = None
        if math.isfinite(max_cost):
            name = name if name in OPTIMAL_NAMES else OPTIMAL
            bound = math.floor(max_cost * COST_SCALE if costs.active else max_cost) + 1
        backend = FastDownward(planner=name, cost_bound=bound)
        # the optimistic algorithms search what is in focus: one optimal search over every real
        # fact follows (incremental's optimal search already saw them all)
        polish = planner not in SEARCH_CONFIGS and not (algorithm == "incremental" and name in OPTIMAL_NAMES)
    missing = unreachable_goal_facts(task)
    if missing:
        stats.status = Status.UNREACHABLE
        stats.message = "goal cannot be reached even optimistically: " + "; ".join(missing)
        stats.total_time = time.monotonic() - start
        log.warning("%s", stats.message)
        return Solution(None, math.inf, (), stats)
    budget = Budget(max_search_calls=max_search_calls, max_stream_calls=max_stream_calls)
    engine = Engine(task, backend, start + max_time, stats, budget)
    engine.compiler = compiler
    outcome = run_algorithm(algorithm, engine, max_iterations=max_iterations, shorten_plan=not polish)
    if polish:
        outcome = optimize(engine, outcome, costs, in_state=results_in_state(algorithm))
    stats.status = outcome.status
    stats.message = outcome.message
    stats.total_time = time.monotonic() - start
    level = logging.INFO if verbose else logging.DEBUG
    log.log(level, "%s: %s after %d iteration(s), %.2f s (search %.2f s in %d call(s), streams %.2f s)",
            algorithm, outcome.status.value, stats.iterations, stats.total_time, stats.search_time,
            stats.search_calls, stats.sampling_time)  # fmt: skip
    if outcome.plan is None:
        return Solution(None, math.inf, (), stats)
    actions = []
    for name, args in outcome.plan:
        schema = task.domain.actions[name]
        actions.append(Action(schema.display, tuple(task.table.value_of(a) for a in args)))
    certificate = tuple(task.display(f) for f in (outcome.check.support if outcome.check else ()))
    cost = costs.plan_cost(outcome.plan)
    if cost > max_cost:
        stats.status = Status.UNSOLVABLE
        stats.message = f"the plan found costs {cost:g}, over max_cost={max_cost:g}"
        log.warning("%s", stats.message)
        return Solution(None, math.inf, (), stats)
    return Solution(actions, cost, certificate, stats)


def skeletons_of(constraints: Any, task) -> Skeletons | None:
    """PDDLStream's ``PlanConstraints(skeletons=...)`` checked against the domain."""
    if constraints is None or not getattr(constraints, "skeletons", None):
        return None
    return Skeletons.from_constraints(constraints.skeletons, bool(getattr(constraints, "exact", True)),
                                      task.domain)  # fmt: skip
