"""The shape of PDDLStream's blocksworld example, written for afford: plain PDDL through
``solve_from_pddl``, and the same problem as a ``PDDLProblem`` with no streams."""

from __future__ import annotations

from afford.planner import And, PDDLProblem, print_solution, solve, solve_from_pddl

DOMAIN_PDDL = """
(define (domain blocksworld)
  (:requirements :strips :equality)
  (:predicates (clear ?x) (on-table ?x) (arm-empty) (holding ?x) (on ?x ?y))
  (:action pickup :parameters (?ob)
    :precondition (and (clear ?ob) (on-table ?ob) (arm-empty))
    :effect (and (holding ?ob) (not (clear ?ob)) (not (on-table ?ob)) (not (arm-empty))))
  (:action putdown :parameters (?ob)
    :precondition (holding ?ob)
    :effect (and (clear ?ob) (arm-empty) (on-table ?ob) (not (holding ?ob))))
  (:action stack :parameters (?ob ?underob)
    :precondition (and (clear ?underob) (holding ?ob))
    :effect (and (arm-empty) (clear ?ob) (on ?ob ?underob) (not (clear ?underob)) (not (holding ?ob))))
  (:action unstack :parameters (?ob ?underob)
    :precondition (and (on ?ob ?underob) (clear ?ob) (arm-empty))
    :effect (and (holding ?ob) (clear ?underob) (not (on ?ob ?underob)) (not (clear ?ob)) (not (arm-empty)))))
"""
PROBLEM_PDDL = """
(define (problem pb4) (:domain blocksworld) (:objects a b c d)
  (:init (on-table a) (on b a) (on c b) (clear c) (on-table d) (clear d) (arm-empty))
  (:goal (and (on a b) (on b c) (on c d))))
"""
INIT = [("on-table", "a"), ("on", "b", "a"), ("on", "c", "b"), ("clear", "c"), ("on-table", "d"),
        ("clear", "d"), ("arm-empty",)]  # fmt: skip
GOAL = And(("on", "a", "b"), ("on", "b", "c"), ("on", "c", "d"))


def main_pddl():
    plan, cost = solve_from_pddl(DOMAIN_PDDL, PROBLEM_PDDL)
    print_solution((plan, cost))
    return plan, cost


def main_pddlstream(algorithm: str = "focused"):
    solution = solve(PDDLProblem(DOMAIN_PDDL, {}, None, {}, INIT, GOAL), algorithm=algorithm, max_time=60)
    print_solution(solution)
    return solution
