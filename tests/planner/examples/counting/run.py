"""The shape of PDDLStream's advanced/counting example, written for afford (imports changed only):
integers made by increment/decrement streams, a goal reached once a large enough one exists."""

from __future__ import annotations

import math

from afford.planner import (
    PDDLProblem,
    StreamInfo,
    create_parser,
    from_fn,
    from_test,
    print_solution,
    solve,
)

DOMAIN_PDDL = """
(define (domain counting)
  (:predicates (Integer ?x) (Large ?x) (Small ?x) (Goal))
  (:action achieve :parameters (?x) :precondition (Large ?x) :effect (Goal)))
"""
STREAM_PDDL = """
(define (stream counting)
  (:stream increment :inputs (?x1) :domain (Integer ?x1) :outputs (?x2) :certified (Integer ?x2))
  (:stream decrement :inputs (?x1) :domain (Integer ?x1) :outputs (?x2) :certified (Integer ?x2))
  (:stream test-large :inputs (?x) :domain (Integer ?x) :certified (Large ?x))
  (:stream test-small :inputs (?x) :domain (Integer ?x) :certified (Small ?x)))
"""


def counting_problem(n: int = 5) -> PDDLProblem:
    stream_map = {
        "increment": from_fn(lambda x: (x + 1,)),
        "decrement": from_fn(lambda x: (x - 1,)),
        "test-large": from_test(lambda x: n <= x),
        "test-small": from_test(lambda x: x <= -n),
    }
    return PDDLProblem(DOMAIN_PDDL, {}, STREAM_PDDL, stream_map, [("Integer", 0)], ("Goal",))


def main(argv: list[str] | None = None, n: int = 5):
    parser = create_parser()
    parser.add_argument("-t", "--max_time", default=math.inf, type=float)
    args = parser.parse_args(argv)
    problem = counting_problem(n)
    info = {"increment": StreamInfo(p_success=0.01, overhead=1), "decrement": StreamInfo(p_success=1, overhead=1)}
    solution = solve(problem, algorithm=args.algorithm, unit_costs=args.unit, stream_info=info,
                     planner="max-astar", effort_weight=1, max_time=args.max_time)  # fmt: skip
    print_solution(solution)
    return problem, solution
