"""The search's problem leaves out the facts no condition, effect or goal can read."""

from __future__ import annotations

from afford.planner import PDDLProblem, Status, solve
from afford.planner.backend import FastDownward

DOMAIN = """
(define (domain notes)
  (:requirements :strips)
  (:predicates (at ?x) (link ?x ?y) (visited ?x) (note ?x))
  (:action walk :parameters (?x ?y)
    :precondition (and (at ?x) (link ?x ?y))
    :effect (and (at ?y) (visited ?y) (not (at ?x)))))
"""


class Recording:
    def __init__(self):
        self.problems: list[str] = []

    def search(self, domain_pddl, problem_pddl, *, time_limit):
        self.problems.append(problem_pddl)
        return FastDownward().search(domain_pddl, problem_pddl, time_limit=time_limit)


def test_facts_of_a_predicate_nothing_reads_are_left_out_but_their_objects_stay():
    init = [("at", "a"), ("link", "a", "b"), ("visited", "a"), ("note", "a"), ("note", "z")]
    backend = Recording()
    solution = solve(PDDLProblem(DOMAIN, {}, None, {}, init, ("and", ("visited", "a"), ("visited", "b"))),
                     "incremental", max_time=60, backend=backend)  # fmt: skip
    assert solution.stats.status is Status.SOLVED
    assert [(a.name, a.args) for a in solution.plan] == [("walk", ("a", "b"))]
    assert backend.problems
    for text in backend.problems:
        assert "(note " not in text  # declared, never read
        assert "(visited a)" in text  # only the goal reads it: kept
        objects = text.split("(:objects", 1)[1].split(")", 1)[0].split()
        assert "z" in objects  # named only by a dropped fact: still an object
