"""The shape of PDDLStream's advanced/adl example, written for afford (only the imports name
afford): ADL preconditions and goals (or, imply, exists, forall) over facts that streams certify.

A room is shut by locks. A key is cut for a lock by a stream; a test says which key opens which
lock. Passing needs every lock open (forall/imply) and the alarm off or answered (or); unlocking
needs some held key that opens the lock (exists)."""

from __future__ import annotations

import math

from afford.planner import PDDLProblem, create_parser, from_fn, from_test, print_solution, solve

DOMAIN_PDDL = """
(define (domain gates)
  (:requirements :strips :equality :adl)
  (:predicates (Lock ?l) (Key ?k) (Opens ?k ?l) (Has ?k) (Open ?l) (Armed) (Answered) (Through)
               (Unreachable))
  (:action take :parameters (?k)
    :precondition (and (Key ?k) (not (Has ?k)))
    :effect (Has ?k))
  (:action unlock :parameters (?l)
    :precondition (and (Lock ?l) (not (Open ?l)) (exists (?k) (and (Has ?k) (Opens ?k ?l))))
    :effect (Open ?l))
  (:action disarm :parameters ()
    :precondition (Armed)
    :effect (not (Armed)))
  (:action pass :parameters ()
    :precondition (and (forall (?l) (imply (Lock ?l) (Open ?l)))
                       (or (not (Armed)) (Answered)))
    :effect (Through)))
"""
STREAM_PDDL = """
(define (stream gates)
  (:stream cut-key :inputs (?l) :domain (Lock ?l) :outputs (?k) :certified (and (Key ?k) (Opens ?k ?l)))
  (:stream test-opens :inputs (?k ?l) :domain (and (Key ?k) (Lock ?l)) :certified (Opens ?k ?l)))
"""


def opens(key, lock) -> bool:
    """A key opens the lock it was cut for, and the master key opens every lock."""
    return key[1] in (lock, "master")


def gates_problem(locks: tuple[str, ...] = ("front", "back"), *, master: bool = False,
                  armed: bool = True) -> PDDLProblem:  # fmt: skip
    init = [("Lock", lock) for lock in locks]
    if master:
        init.append(("Key", ("key", "master")))
    if armed:
        init.append(("Armed",))
    stream_map = {
        "cut-key": from_fn(lambda lock: (("key", lock),)),
        "test-opens": from_test(opens),
    }
    goal = ("or", ("Through",), ("Unreachable",))
    return PDDLProblem(DOMAIN_PDDL, {}, STREAM_PDDL, stream_map, init, goal)


def main(argv: list[str] | None = None, **problem_options):
    parser = create_parser()
    parser.add_argument("-t", "--max_time", default=math.inf, type=float)
    args = parser.parse_args(argv)
    problem = gates_problem(**problem_options)
    solution = solve(problem, algorithm=args.algorithm, unit_costs=args.unit, max_time=args.max_time)
    print_solution(solution)
    return problem, solution
