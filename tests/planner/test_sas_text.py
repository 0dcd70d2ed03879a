"""sas_text writes a translated task byte for byte as the translator's own SASTask.output."""

from __future__ import annotations

import io

import pytest

from afford.planner.sas_text import sas_text
from tests.planner.test_backend import PROBLEM
from tests.planner.test_known_invariants import TOKENS, tokens
from tests.planner.test_plain_pddl import BLOCKS
from tests.planner.test_speed_translate import DOMAIN, fd_task, problem

# conditional and universal effects, action costs with a metric, a negative goal, an axiom
LAMPS = """(define (domain lamps)
  (:requirements :adl :action-costs :derived-predicates)
  (:predicates (on ?l) (wired ?l ?s) (switch ?s) (pressed ?s) (lit) (power))
  (:functions (total-cost) - number)
  (:derived (lit) (exists (?l) (on ?l)))
  (:action press :parameters (?s)
    :precondition (and (switch ?s) (not (pressed ?s)))
    :effect (and (pressed ?s) (forall (?l) (when (and (wired ?l ?s) (power)) (on ?l))) (increase (total-cost) 3)))
  (:action reset :parameters (?s)
    :precondition (pressed ?s)
    :effect (and (not (pressed ?s)) (forall (?l) (when (and (wired ?l ?s) (on ?l)) (not (on ?l))))
                 (increase (total-cost) 1)))
  (:action plug :parameters () :precondition (not (power)) :effect (and (power) (increase (total-cost) 2))))
"""
LAMPS_PROBLEM = """(define (problem two) (:domain lamps) (:objects a b s t)
  (:init (switch s) (switch t) (wired a s) (wired b t) (wired b s) (= (total-cost) 0))
  (:goal (and (lit) (on b) (not (pressed t)) (not (on a))))
  (:metric minimize (total-cost)))
"""


CASES = {
    "rooms (axioms)": (DOMAIN, problem(6)),
    "blocks": (BLOCKS, PROBLEM),
    "blocks unsolvable": (BLOCKS, PROBLEM.replace("(on b c)))", "(holding a)))")),
    "tokens (types, mutexes)": (TOKENS, tokens(True)),
    "lamps (conditional effects, costs)": (LAMPS, LAMPS_PROBLEM),
}


@pytest.mark.parametrize("name", CASES)
def test_sas_text_is_the_translators_own_output(name):
    task = fd_task(*CASES[name])
    own = io.StringIO()
    task.output(own)
    assert sas_text(task) == own.getvalue()


def test_the_cases_cover_every_section_of_the_format():
    texts = [sas_text(fd_task(*case)) for case in CASES.values()]
    lamps = texts[-1]
    assert "begin_metric\n1\n" in lamps and "begin_rule" in lamps  # costs and an axiom
    effects = [line.split() for op in lamps.split("begin_operator")[1:] for line in op.splitlines()[4:-2]]
    assert any(int(effect[0]) > 0 for effect in effects if len(effect) > 3)  # a conditional effect
    assert any("begin_mutex_group" in text for text in texts)
    assert any(text.count("begin_operator") == 0 for text in texts)  # an unsolvable task's empty one
