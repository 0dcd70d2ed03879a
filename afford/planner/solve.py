"""``solve``: the one entry point."""

from __future__ import annotations

import logging
import math
import time

import numpy as np

from afford.planner.algorithms import run_algorithm
from afford.planner.analysis import unreachable_goal_facts
from afford.planner.backend import FastDownward, SearchBackend
from afford.planner.engine import Engine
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
    verbose: bool = False,
    rng: np.random.Generator | None = None,
    backend: SearchBackend | None = None,
) -> Solution:
    """Solve a :class:`PDDLProblem`; never raises for 'no plan' (see ``Solution.stats.status``).

    Raises :class:`PlannerError` subclasses for problems the caller must fix (malformed PDDL,
    unbound streams, bad facts, a stream producing the wrong number of outputs).

    The search is deterministic; ``rng`` is accepted for API symmetry and is not drawn from
    (streams own their randomness). Plans are scored by length (``unit_costs``); the first
    verified plan is returned, so ``success_cost`` only documents intent.
    """
    del rng, success_cost
    if algorithm not in ALGORITHMS:
        raise PlannerError(f"unknown algorithm {algorithm!r}; choose one of {', '.join(ALGORITHMS)}")
    if not unit_costs:
        log.debug("unit_costs=False: action costs are not supported; plans are scored by length")
    start = time.monotonic()
    backend = backend or FastDownward(planner=planner)
    task = compile_problem(problem)
    stats = Stats(algorithm=algorithm)
    missing = unreachable_goal_facts(task)
    if missing:
        stats.status = Status.UNREACHABLE
        stats.message = "goal cannot be reached even optimistically: " + "; ".join(missing)
        stats.total_time = time.monotonic() - start
        log.warning("%s", stats.message)
        return Solution(None, math.inf, (), stats)
    engine = Engine(task, backend, start + max_time, stats)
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
