"""The planning budget of an episode, counted in planner work rather than seconds.

A wall-clock budget makes results depend on how loaded the machine is: the same episode that plans
in 3 s on a quiet machine times out on a busy one. So an episode's budget is a number of
Fast Downward calls (each is a translation plus a search, where planning time goes) and a number
of stream calls (the sampling work), shared by every plan the episode makes. Running out is
recorded as "budget exhausted"; the seconds in `max_planning_time` stay only as a hard safety
limit, recorded as "timeout" when it fires.

Why these figures: on the paper config a solved episode needs 1 search (Tasks 1 and 3) or a
median of 11-19 (Task 2, 20 extra objects), and episodes that exhausted a 60 s budget had made
66-140 searches without finding a plan. 40 searches is about twice what a solved Task 2 episode
needs; 4000 stream calls is far above any solved episode's count, so it bounds a sampler that
proposes nothing useful. Both are the same for every method.
"""

from __future__ import annotations

DEFAULT_MAX_SEARCH_CALLS = 40
DEFAULT_MAX_STREAM_CALLS = 4000


def remaining(limit: int | None, used: int) -> int | None:
    """What is left of a budget (None: unlimited); never negative."""
    return None if limit is None else max(0, limit - used)
