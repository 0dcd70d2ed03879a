"""Widening the focus does not keep the levels raised for the narrower focus."""

from __future__ import annotations

from afford.benchmarks.toys.afford_toy import check_plan, make_problem, make_scene
from afford.planner import Status, solve


def test_widened_focus_plans_at_the_level_the_narrow_focus_failed_from():
    """The mid-air toy: the support is outside the first focus, so two searches fail (levels 3
    and 4) before the focus widens; the wider focus then finds a plan at level 3, where keeping
    level 4 handed the search 9813 facts (4858 placeholders) instead."""
    scene = make_scene(0, seed=0)
    problem = make_problem(scene, "midair", seed=0)
    solution = solve(problem, "focused", max_time=120)
    assert solution.stats.status is Status.SOLVED
    check_plan(scene, problem, solution.plan)
    assert solution.stats.complexity <= 3


DOMAIN = """
(define (domain put)
  (:requirements :strips)
  (:predicates (Pose ?p) (Slot ?p ?q) (Done))
  (:action put :parameters (?p ?q) :precondition (Slot ?p ?q) :effect (Done)))
"""
STREAMS = """
(define (stream put)
  (:stream sample-pose :inputs () :domain () :outputs (?p) :certified (Pose ?p))
  (:stream find-slot :inputs (?p) :domain (Pose ?p) :outputs (?q) :certified (Slot ?p ?q)))
"""


def _put_problem():
    """Poses 0, 1, 2, ...; only poses >= 3 have a slot (find-slot gives nothing on the others)."""
    from afford.planner import PDDLProblem, from_gen_fn

    def poses():
        i = 0
        while True:
            yield (i,)
            i += 1

    def slots(p):
        while True:
            yield (10 * p,) if p >= 3 else None

    streams = {"sample-pose": from_gen_fn(poses), "find-slot": from_gen_fn(slots)}
    return PDDLProblem(DOMAIN, {}, STREAMS, streams, [], ("Done",))


def test_resampling_the_upstream_stream_of_a_failed_call_saves_searches(monkeypatch):
    """With ``Focused.retries`` (default 3), a stream that gave nothing on a value just sampled has that
    value sampled again, in the same refinement, instead of a new search per value."""
    from afford.planner.algorithms import Focused

    retried = solve(_put_problem(), "focused", max_time=60)  # the default: 3 retries
    monkeypatch.setattr(Focused, "retries", 0)
    plain = solve(_put_problem(), "focused", max_time=60)
    for solution in (plain, retried):
        assert solution.stats.status is Status.SOLVED
        [step] = solution.plan
        assert step.name == "put" and step.args[0] >= 3 and step.args[1] == 10 * step.args[0]
    assert retried.stats.search_calls < plain.stats.search_calls
