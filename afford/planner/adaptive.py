"""The ``adaptive`` algorithm (PDDLStream's default): focused search with a queue of skeletons.

PDDLStream's adaptive keeps every optimistic plan (skeleton) whose streams have not yet worked
out, and divides its effort between searching for new skeletons and sampling the queued ones
(``search_sample_ratio``). Here the division is counted in work, not seconds, so that a loaded
machine gives the same plans: after each new skeleton fails, every queued skeleton (the
:attr:`Adaptive.queue_size` most recent) is evaluated once more, with fresh calls of the
instances that failed (see :func:`afford.planner.binding.retry`), before the next search. A
skeleton that needed a lucky sample is thus finished without one more search for it.
"""

from __future__ import annotations

from collections import deque

from afford.planner.algorithms import Closure, Focused, Outcome
from afford.planner.binding import retry
from afford.planner.engine import GroundPlan


class Adaptive(Focused):
    queue_size = 8

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.queue: deque[tuple[GroundPlan, Closure]] = deque(maxlen=self.queue_size)

    def refine_once(self, plan: GroundPlan, closure: Closure) -> Outcome | None:
        return Focused.refine(self, plan, closure)

    def refine(self, plan: GroundPlan, closure: Closure) -> Outcome | None:
        outcome = self.refine_once(plan, closure)
        if outcome is not None:
            return outcome
        for queued_plan, queued_closure in list(self.queue):
            outcome = retry(self, queued_plan, queued_closure)
            if outcome is not None:
                return outcome
        self.queue.append((plan, closure))
        return None
