"""Length- or cost-optimal plans over the sampled values, after a greedy search found one.

The optimistic algorithms search greedily (their optimistic plans are many and are thrown
away); once one of them is verified on real values, the test streams are called on the
sampled values not tested yet, and one optimal A* search over the real facts alone, bounded
by the plan's cost, either proves it optimal over the values sampled so far or returns a
cheaper plan (checked on the real facts like every plan). So a plan never holds two
moves back to back when one would do, at the price of one more search per solve.

The algorithm's own step removal (:func:`afford.planner.algorithms.shorten`) is then skipped
(``run_algorithm(..., shorten_plan=False)``): the optimal search finds any plan it would.
Where that search cannot run or cannot prove the plan optimal (no time or budget left, the
tests capped, a plan that fails its check), the plan is shortened here instead.
"""

from __future__ import annotations

import logging
import math

from afford.planner.algorithms import Outcome, seed_focus, shorten
from afford.planner.backend import OPTIMAL, FastDownward, SearchStatus
from afford.planner.costs import COST_SCALE, CostModel
from afford.planner.engine import BudgetSpent, Engine, TimeUp
from afford.planner.evaluate import FactIndex

log = logging.getLogger("afford.planner")


MAX_TEST_CALLS = 5000  # tests called on the sampled values before the optimal search, at most


def plan_view(engine: Engine, plan) -> FactIndex:
    """The real facts over the values an optimistic algorithm starts from (the goal's, their
    neighbours', the lone ones: :func:`seed_focus`) and those the plan uses, with what they
    were made from: the distractors a plan never touched are left out, as in its searches."""
    focus = set(seed_focus(engine))
    for _, args in plan:
        for a in args:
            focus |= engine.roots.get(a, frozenset((a,)))
    return FactIndex(f for f in engine.real if all(engine.roots.get(a, frozenset()) <= focus for a in f.args))


def evaluate_tests(engine: Engine, view: FactIndex | None = None) -> tuple[int, bool]:
    """Call the test streams on the real facts that no algorithm step has tested yet (the
    optimistic algorithms test only what their plans needed), so that the optimal search sees
    every pair of sampled values that passes; return how many were called, and whether every
    one was (False: :data:`MAX_TEST_CALLS` reached, the rest left untested)."""
    called = 0
    view = engine.real if view is None else view
    for fact in list(view):
        for spec, inputs in engine.triggered(view, fact, tests=True):
            inst = engine.instance(spec, inputs)
            if inst.calls == 0:
                if called >= MAX_TEST_CALLS:
                    log.debug("optimal search: %d tests called, the rest left untested", called)
                    return called, False
                engine.call(inst)
                called += 1
    return called, True


def optimize(engine: Engine, outcome: Outcome, costs: CostModel, *, memory_limit: str = "4G") -> Outcome:
    """A cheaper plan over the real facts than ``outcome``'s, if one exists (else ``outcome``,
    shortened by :func:`shorten` unless the optimal search proved it optimal)."""
    if outcome.plan is None or not outcome.plan:
        return outcome
    cost = costs.plan_cost(outcome.plan)
    if not math.isfinite(cost):
        return shorten(engine, outcome)
    bound = round(cost * COST_SCALE) if costs.active else len(outcome.plan)
    # with costs, every real fact (a cheaper plan may use values no plan needed so far); by
    # length, the values in view (a shorter plan rarely needs a distractor, and searching every
    # real fact tripled Task 1's median with 20 extra objects: 0.23 s -> 0.71 s over 10 seeds)
    try:
        view = None if costs.active else plan_view(engine, outcome.plan)
        _, complete = evaluate_tests(engine, view)
        if view is not None:
            view = plan_view(engine, outcome.plan)
    except (TimeUp, BudgetSpent):
        return shorten(engine, outcome)
    saved = engine.backend
    engine.backend = FastDownward(planner=OPTIMAL, memory_limit=memory_limit, cost_bound=bound)
    try:
        result = engine.search(engine.real if view is None else view)
    except (TimeUp, BudgetSpent) as stop:
        log.debug("no optimal search after the plan was found (%s)", type(stop).__name__)
        return shorten(engine, outcome)
    finally:
        engine.backend = saved
    if result.status is not SearchStatus.SOLVED or result.plan is None:
        if result.status is SearchStatus.UNSOLVABLE and complete:
            log.debug("the plan (cost %g) is optimal over the sampled values", cost)
            return outcome
        return shorten(engine, outcome)
    plan = list(result.plan)
    try:
        check = engine.check_plan(plan, engine.real, lazy_tests=True)
    except (TimeUp, BudgetSpent):
        return shorten(engine, outcome)
    if not check.ok or costs.plan_cost(plan) >= cost:
        return shorten(engine, outcome)
    log.debug("optimal search over the sampled values: cost %g instead of %g", costs.plan_cost(plan), cost)
    return Outcome(outcome.status, plan, check, outcome.message)
