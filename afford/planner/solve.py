"""``solve``: the one entry point."""

from __future__ import annotations

import logging
import math
import time
from typing import Any

import numpy as np

from afford.planner.algorithms import run_algorithm
from afford.planner.analysis import unreachable_goal_facts
from afford.planner.backend import FastDownward, SearchBackend
from afford.planner.compat import check_algorithm, pddlstream_keywords, search_planner
from afford.planner.engine import Budget, Engine
from afford.planner.errors import PlannerError
from afford.planner.problem import PDDLProblem, compile_problem
from afford.planner.solution import Action, Solution, Stats, Status

log = logging.getLogger("afford.planner")

ALGORITHMS = ("incremental", "focused")


def solve(
    problem: PDDLProblem,
    algorithm: str = "focused",
    *,
    max_time: float = 60.0,
    success_cost: float = math.inf,
    unit_costs: bool = True,
    planner: str = "lazy-greedy-ff-lm",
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
    (streams own their randomness). Plans are scored by length (``unit_costs``); the first
    verified plan is returned, so ``success_cost`` only documents intent.

    PDDLStream's other keywords (``stream_info``, ``constraints``, ``max_planner_time``, ...)
    are accepted: see :mod:`afford.planner.compat` for which are honoured and which ignored;
    an unknown keyword, or one afford cannot honour (skeleton constraints), raises.
    """
    del rng, success_cost
    pddlstream_keywords(pddlstream_options)
    if pddlstream_options.get("debug"):
        verbose = True
    if max_iterations is not None and not math.isfinite(max_iterations):
        max_iterations = None
    check_algorithm(algorithm)
    if algorithm not in ALGORITHMS:
        raise PlannerError(f"unknown algorithm {algorithm!r}; choose one of {', '.join(ALGORITHMS)}")
    if not unit_costs:
        log.debug("unit_costs=False: action costs are not supported; plans are scored by length")
    start = time.monotonic()
    backend = backend or FastDownward(planner=search_planner(planner, "lazy-greedy-ff-lm"))
    task = compile_problem(problem)
    stats = Stats(algorithm=algorithm)
    missing = unreachable_goal_facts(task)
    if missing:
        stats.status = Status.UNREACHABLE
        stats.message = "goal cannot be reached even optimistically: " + "; ".join(missing)
        stats.total_time = time.monotonic() - start
        log.warning("%s", stats.message)
        return Solution(None, math.inf, (), stats)
    budget = Budget(max_search_calls=max_search_calls, max_stream_calls=max_stream_calls)
    engine = Engine(task, backend, start + max_time, stats, budget)
    outcome = run_algorithm(algorithm, engine, max_iterations=max_iterations)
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
    return Solution(actions, float(len(actions)), certificate, stats)
