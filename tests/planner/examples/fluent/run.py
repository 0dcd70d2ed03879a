"""The shape of PDDLStream's advanced/fluent example, written for afford (imports changed only):
a stream and a test that see the state's facts (``:fluents``)."""

from __future__ import annotations

from afford.planner import And, PDDLProblem, print_solution, solve_focused

DOMAIN_PDDL = """
(define (domain fluent)
  (:requirements :strips)
  (:predicates (Block ?o) (OnTable ?o) (Holding ?o) (Feasible ?o ?t) (Cleanable ?o) (Clean ?o) (Cooked ?o))
  (:action pick :parameters (?o ?t)
    :precondition (and (OnTable ?o) (Feasible ?o ?t))
    :effect (and (Holding ?o) (not (OnTable ?o))))
  (:action clean :parameters (?o) :precondition (Cleanable ?o) :effect (Clean ?o))
  (:action cook :parameters (?o)
    :precondition (and (Block ?o) (Clean ?o))
    :effect (and (Cooked ?o) (not (Clean ?o)))))
"""
STREAM_PDDL = """
(define (stream fluent)
  (:stream sample-feasible :inputs (?o) :domain (Block ?o) :fluents (OnTable)
    :outputs (?t) :certified (Feasible ?o ?t))
  (:stream test-cleanable :inputs (?o) :domain (Block ?o) :fluents (Cooked) :certified (Cleanable ?o)))
"""
WITHOUT_FLUENT_TEST = STREAM_PDDL.replace(
    "(:stream test-cleanable :inputs (?o) :domain (Block ?o) :fluents (Cooked) :certified (Cleanable ?o))", "")


def feasible(o, fluents=()):
    """A trajectory for picking o, unless b2 is on the table and o is another block."""
    if any(f[0].lower() == "ontable" and f[1] == "b2" and o != "b2" for f in fluents):
        return None
    return ([0, 1],)


def problem(stream_pddl: str = STREAM_PDDL, goal=None) -> PDDLProblem:
    from afford.planner import from_fn, from_test

    stream_map = {"sample-feasible": from_fn(feasible)}
    if "test-cleanable" in stream_pddl:
        stream_map["test-cleanable"] = from_test(lambda o, fluents=(): True)
    init = [("Block", "b1"), ("Block", "b2"), ("OnTable", "b1"), ("OnTable", "b2")]
    return PDDLProblem(DOMAIN_PDDL, {}, stream_pddl, stream_map, init,
                       goal or And(("Clean", "b1"), ("Cooked", "b1")))  # fmt: skip


def main(stream_pddl: str = STREAM_PDDL, goal=None):
    solution = solve_focused(problem(stream_pddl, goal), max_time=60)
    print_solution(solution)
    return solution
