"""Compiling a problem shows an init fact's values only when an error names the fact."""

import pytest

from afford.planner import PDDLProblem, ProblemError, solve
from afford.planner.problem import compile_problem

TYPED = """(define (domain typed) (:requirements :strips :typing)
  (:types block place - object)
  (:predicates (at ?b - block ?p - place) (free ?p - place))
  (:action go :parameters (?b - block ?from ?to - place)
    :precondition (and (at ?b ?from) (free ?to)) :effect (and (at ?b ?to) (not (at ?b ?from)))))"""


class Shown:
    """A value that counts how often it is shown (repr), as numpy arrays are costly to show."""

    shown = 0

    def __init__(self, label: str):
        self.label = label

    def __repr__(self) -> str:
        Shown.shown += 1
        return f"Shown({self.label})"


def test_compiling_shows_no_init_value_when_nothing_is_wrong():
    places = [Shown(f"p{i}") for i in range(50)]
    init = [("at", "b1", places[0])] + [("free", p) for p in places]
    Shown.shown = 0
    task = compile_problem(PDDLProblem(TYPED, {}, None, {}, init, ("at", "b1", places[1])))
    assert len(task.init) == 51
    assert Shown.shown == 0


def test_a_type_conflict_still_names_the_init_fact_with_its_values():
    place = Shown("p1")
    init = [("at", "b1", place), ("free", "b1")]
    with pytest.raises(ProblemError, match=r"init fact \(free b1\): 'b1' is used both as"):
        solve(PDDLProblem(TYPED, {}, None, {}, init, ("at", "b1", place)))
    with pytest.raises(ProblemError, match=r"init fact \(at Shown\(p1\) b1\)"):
        solve(PDDLProblem(TYPED, {}, None, {}, [("free", place), ("at", place, "b1")], ("at", "b1", place)))
