"""The ``binding`` algorithm: focused, but a failed skeleton is evaluated again before replanning.

PDDLStream's ``binding`` keeps the outputs a stream plan has already bound and samples again
what failed, instead of throwing the optimistic plan away after one try. Here: when the stream
plan of an optimistic plan fails (a stream gave nothing, or the bound plan fails a step), the
same plan is evaluated again up to :attr:`Binding.retries` times. Each retry keeps the results
of the real-input stream instances that did not fail, and calls again those that failed or made
the failing step's values (the instances the focused algorithm disables); streams on their
outputs are called again. Then, as in focused, the search is asked for a new plan.
"""

from __future__ import annotations

import logging
from dataclasses import replace

from afford.planner.algorithms import Closure, Focused, Outcome
from afford.planner.engine import GroundPlan

log = logging.getLogger("afford.planner")


def retry(focused: Focused, plan: GroundPlan, closure: Closure) -> Outcome | None:
    """Evaluate ``plan``'s streams again, with fresh calls of the instances that failed."""
    producer = {}
    for fact, node in closure.producer.items():
        if node.call_index is not None and (node.spec.name, node.inputs) in focused.disabled:
            node = replace(node, call_index=None)  # a new call of the instance, not the old result
        producer[fact] = node
    log.debug("%s: evaluating the same skeleton again", type(focused).__name__.lower())
    return focused.refine_once(plan, Closure(closure.facts, producer, closure.capped, closure.placeholders))


class Binding(Focused):
    retries = 3

    def refine_once(self, plan: GroundPlan, closure: Closure) -> Outcome | None:
        return Focused.refine(self, plan, closure)

    def refine(self, plan: GroundPlan, closure: Closure) -> Outcome | None:
        outcome = self.refine_once(plan, closure)
        for _ in range(self.retries):
            if outcome is not None:
                return outcome
            outcome = retry(self, plan, closure)
        return outcome
