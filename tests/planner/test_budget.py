"""The planning budget is counted in work: same problem and seed, same plan and counters,
however slow the machine; the wall-clock limit is only a safety net with its own status."""

import math
import time

import pytest

import afford.planner.engine as engine_module
from afford.benchmarks.toys.one_d import check_plan, make_problem, make_world
from afford.planner import FastDownward, Status, solve


class SlowClock:
    """A stand-in for the ``time`` module whose clock runs fast: every reading is 0.25 s later
    than the last, as on a machine so loaded that each step takes a quarter of a second."""

    def __init__(self):
        self.offset = 0.0

    def monotonic(self) -> float:
        self.offset += 0.25
        return time.monotonic() + self.offset


class SlowBackend:
    """Fast Downward, made slower by a sleep before every call."""

    def __init__(self):
        self.inner = FastDownward()

    def search(self, domain_pddl, problem_pddl, *, time_limit):
        time.sleep(0.05)
        return self.inner.search(domain_pddl, problem_pddl, time_limit=time_limit)


def _run(algorithm, **kw):
    world = make_world(4, seed=3)
    solution = solve(make_problem(world, seed=11), algorithm, max_time=1e5, max_search_calls=50, **kw)
    plan = [(a.name, tuple(repr(x) for x in a.args)) for a in solution.plan or ()]
    st = solution.stats
    return world, solution, (plan, st.status, st.iterations, st.search_calls, st.stream_calls, st.complexity)


@pytest.mark.parametrize("algorithm", ["incremental", "focused"])
def test_counters_and_plan_do_not_depend_on_the_clock(algorithm, monkeypatch):
    world, solution, quiet = _run(algorithm, backend=FastDownward())  # the search SlowBackend wraps
    assert solution.stats.status is Status.SOLVED
    check_plan(world, solution.plan)
    monkeypatch.setattr(engine_module, "time", SlowClock())
    _, _, loaded = _run(algorithm, backend=SlowBackend())
    assert loaded == quiet


def test_search_budget_ends_with_budget_exhausted_not_timeout():
    world = make_world()
    solution = solve(make_problem(world, sampler_fails=True), "focused", max_time=60, max_search_calls=3)
    assert solution.plan is None
    assert solution.stats.status is Status.BUDGET_EXHAUSTED
    assert solution.stats.search_calls == 3
    assert "max_search_calls" in solution.stats.message


@pytest.mark.parametrize("algorithm", ["incremental", "focused"])
def test_stream_budget_stops_at_exactly_that_many_calls(algorithm):
    world = make_world()
    solution = solve(make_problem(world, sampler_fails=True), algorithm, max_time=60, max_stream_calls=40)
    assert solution.stats.status is Status.BUDGET_EXHAUSTED
    assert sum(solution.stats.stream_calls.values()) == 40


def test_max_time_is_a_safety_limit_with_its_own_status():
    world = make_world()
    solution = solve(make_problem(world, sampler_fails=True), "focused", max_time=1.0)
    assert solution.stats.status is Status.TIMEOUT
    assert "safety" in solution.stats.message


def test_infinite_max_time_is_accepted():
    world = make_world()
    solution = solve(make_problem(world), "focused", max_time=math.inf)
    assert solution.stats.status is Status.SOLVED
    check_plan(world, solution.plan)
