"""The shape of PDDLStream's advanced/defer example, written for afford (only the imports name
afford): a motion stream that PDDLStream would defer (``StreamInfo(defer_fn=defer_unique)``),
a region test that never holds (``from_test(empty_test)``), a constant pose sampler
(``from_constant``), and a goal reached through a derived predicate.

A gripper on a line carries a crate onto a shelf. Configurations are the cell above a pose;
a motion is the straight segment between two configurations."""

from __future__ import annotations

import math

import numpy as np

from afford.planner import (
    PDDLProblem,
    StreamInfo,
    create_parser,
    defer_unique,
    empty_test,
    from_constant,
    from_fn,
    from_test,
    never_defer,
    print_solution,
    solve,
)

DOMAIN_PDDL = """
(define (domain shelf)
  (:requirements :strips :derived-predicates)
  (:predicates (Conf ?q) (Crate ?c) (Pose ?p) (Contain ?p ?r) (Kin ?q ?p) (Motion ?q1 ?t ?q2)
               (AtPose ?c ?p) (AtConf ?q) (Holding ?c) (HandEmpty) (On ?c ?r))
  (:action move :parameters (?q1 ?t ?q2)
    :precondition (and (Motion ?q1 ?t ?q2) (AtConf ?q1))
    :effect (and (AtConf ?q2) (not (AtConf ?q1))))
  (:action pick :parameters (?c ?p ?q)
    :precondition (and (Crate ?c) (Kin ?q ?p) (AtConf ?q) (AtPose ?c ?p) (HandEmpty))
    :effect (and (Holding ?c) (not (AtPose ?c ?p)) (not (HandEmpty))))
  (:action place :parameters (?c ?p ?q)
    :precondition (and (Crate ?c) (Kin ?q ?p) (AtConf ?q) (Holding ?c))
    :effect (and (AtPose ?c ?p) (HandEmpty) (not (Holding ?c))))
  (:derived (On ?c ?r) (exists (?p) (and (Crate ?c) (Contain ?p ?r) (AtPose ?c ?p)))))
"""
STREAM_PDDL = """
(define (stream shelf)
  (:stream test-pose :inputs (?p ?r) :domain (and (Pose ?p) (Shelf ?r)) :certified (Contain ?p ?r))
  (:stream sample-pose :inputs (?r) :domain (Shelf ?r) :outputs (?p) :certified (and (Pose ?p) (Contain ?p ?r)))
  (:stream inv-kin :inputs (?p) :domain (Pose ?p) :outputs (?q) :certified (and (Conf ?q) (Kin ?q ?p)))
  (:stream motion :inputs (?q1 ?q2) :domain (and (Conf ?q1) (Conf ?q2)) :outputs (?t)
    :certified (Motion ?q1 ?t ?q2)))
"""
ABOVE = np.array([0, 1])
SHELF_POSE = np.array([3, 0])
CRATE_POSE = np.array([1, 0])
START = np.array([0, 0])


def segment(q1, q2) -> tuple:
    return ([q1, q2],)


def shelf_problem(motions: list | None = None) -> PDDLProblem:
    """``motions``, if given, records the inputs of every motion call."""

    def motion(q1, q2):
        if motions is not None:
            motions.append((tuple(q1), tuple(q2)))
        return segment(q1, q2)

    stream_map = {
        "test-pose": from_test(empty_test),
        "sample-pose": from_constant((SHELF_POSE,)),
        "inv-kin": from_fn(lambda p: (p + ABOVE,)),
        "motion": from_fn(motion),
    }
    init = [("Conf", START), ("AtConf", START), ("HandEmpty",), ("Crate", "crate"), ("Pose", CRATE_POSE),
            ("AtPose", "crate", CRATE_POSE), ("Shelf", "shelf")]  # fmt: skip
    return PDDLProblem(DOMAIN_PDDL, {}, STREAM_PDDL, stream_map, init, ("On", "crate", "shelf"))


def main(argv: list[str] | None = None, *, defer: bool = True, motions: list | None = None):
    parser = create_parser()
    parser.add_argument("-t", "--max_time", default=math.inf, type=float)
    args = parser.parse_args(argv)
    problem = shelf_problem(motions)
    stream_info = {"motion": StreamInfo(defer_fn=defer_unique if defer else never_defer)}
    solution = solve(problem, algorithm=args.algorithm, unit_costs=args.unit, stream_info=stream_info,
                     replan_actions={"pick"}, max_time=args.max_time)  # fmt: skip
    print_solution(solution)
    return problem, solution
