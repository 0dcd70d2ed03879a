"""Length- or cost-optimal plans over the sampled values, after a greedy search found one.

The optimistic algorithms search greedily (their optimistic plans are many and are thrown
away); once one of them is verified on real values, the test streams are called on the
sampled values not tested yet, and one optimal A* search over the real facts alone, bounded
by the plan's cost, either proves it optimal over the values sampled so far or returns a
cheaper plan (checked on the real facts like every plan).

That search also sees one optimistic layer (:func:`optimistic_layer`): the next result of every
stream instance on the sampled values that can still give one, as placeholders. A greedy plan
may reach a configuration through another (two moves back to back) where the direct motion was
never sampled, and over the sampled values alone that plan is optimal; with the layer, the
shorter plan is found, its new streams are called as the focused algorithm calls them, and it is
kept if it passes on the real facts. After :data:`MAX_SHORTCUTS` such plans whose streams fail,
the search sees the real facts alone. So a plan never holds two moves back to back when one
would do, at the price of one more search per solve (more only where a shorter plan is tried).

The algorithm's own step removal (:func:`afford.planner.algorithms.shorten`) is then skipped
(``run_algorithm(..., shorten_plan=False)``): the optimal search finds any plan it would.
Where that search cannot run or cannot prove the plan optimal (no time or budget left, the
tests capped, a plan that fails its check), the plan is shortened here instead.
"""

from __future__ import annotations

import logging
import math

from afford.planner.algorithms import (
    Closure,
    Focused,
    OptNode,
    Outcome,
    real_where,
    real_within,
    seed_focus,
    shorten,
)
from afford.planner.backend import OPTIMAL, FastDownward, SearchStatus
from afford.planner.costs import COST_SCALE, CostModel
from afford.planner.engine import BudgetSpent, Engine, TimeUp
from afford.planner.evaluate import FactIndex
from afford.planner.logic import Fact

log = logging.getLogger("afford.planner")


MAX_TEST_CALLS = 5000  # tests called on the sampled values before the optimal search, at most
MAX_SHORTCUTS = 1  # shorter optimistic plans whose streams failed, at most, before real facts alone (0: none)


def plan_view(engine: Engine, plan) -> FactIndex:
    """The real facts over the values an optimistic algorithm starts from (the goal's, their
    neighbours', the lone ones: :func:`seed_focus`) and those the plan uses, with what they
    were made from: the distractors a plan never touched are left out, as in its searches."""
    focus = set(seed_focus(engine))
    for _, args in plan:
        for a in args:
            focus |= engine.roots.get(a, frozenset((a,)))
    return real_within(engine, focus)


def evaluate_tests(engine: Engine, view: FactIndex | None = None) -> tuple[int, bool]:
    """Call the test streams on the real facts that no algorithm step has tested yet (the
    optimistic algorithms test only what their plans needed), so that the optimal search sees
    every pair of sampled values that passes; return how many were called, and whether every
    one was (False: :data:`MAX_TEST_CALLS` reached, the rest left untested)."""
    called = 0
    view = engine.real if view is None else view
    for fact in list(view):
        for spec, inputs in engine.triggered(view, fact, tests=True):
            if spec.fluents:
                continue  # its answer depends on the state: called only for a plan's step
            inst = engine.instance(spec, inputs)
            if inst.calls == 0:
                if called >= MAX_TEST_CALLS:
                    log.debug("optimal search: %d tests called, the rest left untested", called)
                    return called, False
                engine.call(inst)
                called += 1
    return called, True


def plan_facts(engine: Engine, plan) -> FactIndex:
    """The real facts over the values ``plan`` names (and constants): where a shortcut between
    them, such as the direct motion between two of its configurations, would start."""
    values = {a for _, args in plan for a in args} | set(engine.task.table.constants)
    return real_where(engine, values.__contains__)


def optimistic_layer(focused: Focused, facts: FactIndex, source: FactIndex) -> Closure:
    """``facts`` and, for each stream instance on the real values of ``source`` that can still
    give a result (not exhausted, not disabled by ``focused``), its next result as placeholders
    (fed to no further stream): what one more call of a stream could add to a plan over the
    sampled values. A ``:fluents`` instance is called in the state of the step that uses it."""
    engine = focused.engine
    db = FactIndex(facts)
    producer: dict[Fact, OptNode] = {}
    seen: set[tuple[str, tuple[str, ...]]] = set()
    placeholders = 0
    for fact in list(source):
        for spec, inputs in engine.triggered(source, fact, tests=False):
            key = (spec.name, inputs)
            if key in seen or key in focused.disabled:
                continue
            seen.add(key)
            call_index = None
            if not spec.fluents:
                inst = engine.instance(spec, inputs)
                if inst.exhausted:
                    continue
                call_index = inst.calls
            binding = dict(zip(spec.inputs, inputs, strict=True))
            dom = tuple(Fact(a.predicate, tuple(binding.get(x, x) for x in a.args)) for a in spec.domain)
            outputs = focused.placeholders_for(spec, inputs, call_index)
            placeholders += len(outputs)
            node = OptNode(spec, inputs, outputs, dom, call_index)
            binding.update(zip(spec.outputs, outputs, strict=True))
            for atom in spec.certified:
                new = engine.task.add_fact(atom.predicate, tuple(binding.get(x, x) for x in atom.args),
                                           f"stream {spec.name}")  # fmt: skip
                if db.add(new):
                    producer[new] = node
    return Closure(db, producer, False, placeholders)


def optimize(
    engine: Engine, outcome: Outcome, costs: CostModel, *, memory_limit: str = "4G", max_shortcuts: int | None = None,
    in_state: bool | None = None,
) -> Outcome:
    """A cheaper plan over the real facts and one optimistic layer than ``outcome``'s, if one
    exists and its streams work out (else ``outcome``, shortened by :func:`shorten` unless the
    optimal search proved it optimal). ``max_shortcuts`` (default :data:`MAX_SHORTCUTS`) of 0
    searches the real facts alone (the behaviour before the layer, kept as an option).
    ``in_state`` (default ``Focused.results_in_state``; solve() passes False after incremental,
    which calls fluent streams at init only): plans must use fluent results in their states."""
    max_shortcuts = MAX_SHORTCUTS if max_shortcuts is None else max_shortcuts
    if outcome.plan is None or not outcome.plan:
        return outcome
    if not math.isfinite(costs.plan_cost(outcome.plan)):
        return shorten(engine, outcome, in_state=Focused.results_in_state if in_state is None else in_state)
    focused = Focused(engine)
    if in_state is not None:
        focused.results_in_state = in_state
    focused.focus = None  # the view below decides which values the search sees
    focused.disabled |= outcome.failed  # what failed the algorithm's plans is not offered again
    best, failures = outcome, 0
    saved = engine.backend
    try:
        while True:
            cost = costs.plan_cost(best.plan)
            # with costs, every real fact (a cheaper plan may use values no plan needed so far);
            # by length, the values in view (a shorter plan rarely needs a distractor, and
            # searching every real fact tripled Task 1's median with 20 extra objects: 0.23 s ->
            # 0.71 s over 10 seeds)
            view = None if costs.active else plan_view(engine, best.plan)
            _, complete = evaluate_tests(engine, view)
            facts = engine.real if costs.active else plan_view(engine, best.plan)
            closure = (optimistic_layer(focused, facts, plan_facts(engine, best.plan)) if failures < max_shortcuts
                       else Closure(FactIndex(facts), {}, False, 0))  # fmt: skip
            bound = round(cost * COST_SCALE) if costs.active else len(best.plan)
            engine.backend = FastDownward(planner=OPTIMAL, memory_limit=memory_limit, cost_bound=bound)
            result = engine.search(closure.facts)
            engine.backend = saved
            if result.status is not SearchStatus.SOLVED or result.plan is None:
                if result.status is SearchStatus.UNSOLVABLE and complete:
                    log.debug("the plan (cost %g) is optimal over the sampled values", cost)
                    return best
                return shorten(engine, best, in_state=focused.results_in_state)
            found = focused.refine(list(result.plan), closure)
            if found is None and not closure.producer:
                # a plan of real facts alone that is no plan (a fluent result used outside the
                # state it was made for): the search would return it again
                return shorten(engine, best, in_state=focused.results_in_state)
            if found is None:
                failures += 1
                log.debug("a cheaper optimistic plan failed (%d of %d)", failures, max_shortcuts)
                continue
            if costs.plan_cost(found.plan) >= cost:
                return shorten(engine, best, in_state=focused.results_in_state)
            log.debug("optimal search over the sampled values: cost %g instead of %g", costs.plan_cost(found.plan), cost)
            best = Outcome(outcome.status, found.plan, found.check, outcome.message)
    except (TimeUp, BudgetSpent) as stop:
        log.debug("no optimal search after the plan was found (%s)", type(stop).__name__)
        return shorten(engine, best, in_state=focused.results_in_state)
    finally:
        engine.backend = saved
