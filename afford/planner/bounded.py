"""Whether a plan of at most k steps exists, by breadth-first search over a small problem's states.

Why: once the focused algorithm's plan is verified, :func:`afford.planner.optimize.optimize`
asks one optimal A* search, bounded by the plan's length, whether a shorter plan exists over
the sampled values. On Tasks 1 and 3 the answer was no on every seed measured, and that one
call (the translator and a search process) was about a third of a solve. The question is small:
Task 3's 8-step plan leaves at most 7 steps, over about 30 reachable states. This module answers
it exactly, over the same problem the search would get (the same pruned, rewritten domain, init
facts and objects), with the planner's own evaluator (the one every plan check uses). The engine
calls Fast Downward only when this finds a plan (so that the plan is the search's own) or gives
up (:data:`MAX_STATES`); a "no" is the search's "unsolvable" without the call.
"""

from __future__ import annotations

from collections.abc import Callable

from afford.planner.domain import Domain
from afford.planner.evaluate import Evaluator, FactIndex, normalize, typed_normal
from afford.planner.logic import And, Atom, Fact, Formula

# distinct states generated before the search gives up (work, not time): tasks 1-5 needed at most
# 31 (seeds 0-4); at 256 the 1-D blocker toy (16 steps) spent about 60 ms of CPU before giving up
MAX_STATES = 64
# plans longer than this are not looked for (None at once): the states within reach grow with the
# depth, and at 64 states the 1-D blocker toy's 15-step bound still cost 10-30% of its solves
# (CPU, n = 5) in proofs that gave up; tasks 1-5 ask for at most 7 steps
MAX_STEPS = 8


def plan_within(
    domain: Domain, init: list[Fact], goal: Formula, object_types: dict[str, str], steps: int,
    *, max_states: int = MAX_STATES, max_steps: int = MAX_STEPS, check: Callable[[], None] | None = None,
) -> bool | None:  # fmt: skip
    """True if some plan of at most ``steps`` actions of ``domain`` reaches ``goal`` from
    ``init`` (closed world; derived predicates evaluated in each state; quantifiers range over
    ``object_types``, which must be the problem's objects), False if none does, None if more
    than ``max_states`` states were generated first or ``steps`` exceeds ``max_steps``. ``check``
    is called before each state's expansion (the engine's deadline).

    The answer does not depend on the order states are visited in: False only after every
    state within ``steps`` was expanded, and True and None both send the caller to the search."""
    if steps > max_steps:
        return None
    fluents = domain.fluents
    static = FactIndex(f for f in init if f.predicate not in fluents)
    start = frozenset(f for f in init if f.predicate in fluents)
    schemas = [(s, _fluents_first(typed_normal(s.parameters, s.precondition), fluents, domain))
               for s in domain.actions.values()]  # fmt: skip
    goal = normalize(goal)
    seen = {start}
    frontier = [start]
    for depth in range(steps + 1):
        following: list[frozenset[Fact]] = []
        for state in frontier:
            if check is not None:
                check()
            ev = Evaluator(domain, [static, FactIndex(state)], object_types)
            if next(ev.normal_solutions(goal), None) is not None:
                return True
            if depth == steps:
                continue
            for schema, pre in schemas:
                for b, _ in ev.normal_solutions(pre):
                    deleted, added = schema.effects(b)
                    after = (state - frozenset(deleted)) | frozenset(added)  # an atom both deleted and added stays (PDDL)
                    if after not in seen:
                        if len(seen) >= max_states:
                            return None
                        seen.add(after)
                        following.append(after)
        if not following:
            return False
        frontier = following
    return False


def _fluents_first(pre: Formula, fluents: frozenset[str], domain: Domain) -> Formula:
    """A normalised precondition with its atoms of fluent (non-derived) predicates joined first,
    the rest in their order. Why: the state's few fluent facts bind most variables (Task 3's
    move: its one ``AtConf`` before all 81 ``Motion`` facts), so each state's join tries a
    handful of rows instead of every static one. The solutions are the same set; only the
    order of the successors changes, and the answer does not depend on it (see
    :func:`plan_within`: False only after every state within the bound was expanded)."""
    if not isinstance(pre, And):
        return pre

    def leads(p: Formula) -> bool:
        return isinstance(p, Atom) and p.predicate in fluents and p.predicate not in domain.axioms

    first = [p for p in pre.parts if leads(p)]
    return And((*first, *(p for p in pre.parts if not leads(p)))) if first else pre
