import pytest

from afford.planner import PDDLProblem, Status, solve

BLOCKS = """
(define (domain blocksworld)
  (:requirements :strips)
  (:predicates (on ?x ?y) (ontable ?x) (clear ?x) (handempty) (holding ?x))
  (:action pick-up :parameters (?x)
    :precondition (and (clear ?x) (ontable ?x) (handempty))
    :effect (and (not (ontable ?x)) (not (clear ?x)) (not (handempty)) (holding ?x)))
  (:action put-down :parameters (?x)
    :precondition (holding ?x)
    :effect (and (not (holding ?x)) (clear ?x) (handempty) (ontable ?x)))
  (:action stack :parameters (?x ?y)
    :precondition (and (holding ?x) (clear ?y))
    :effect (and (not (holding ?x)) (not (clear ?y)) (clear ?x) (handempty) (on ?x ?y)))
  (:action unstack :parameters (?x ?y)
    :precondition (and (on ?x ?y) (clear ?x) (handempty))
    :effect (and (holding ?x) (clear ?y) (not (clear ?x)) (not (handempty)) (not (on ?x ?y)))))
"""

INIT = [("CLEAR", "c"), ("on", "c", "a"), ("ontable", "a"), ("clear", "b"), ("ontable", "b"), ("handempty",)]
PRE = {
    "pick-up": lambda x: {("clear", x), ("ontable", x), ("handempty",)},
    "put-down": lambda x: {("holding", x)},
    "stack": lambda x, y: {("holding", x), ("clear", y)},
    "unstack": lambda x, y: {("on", x, y), ("clear", x), ("handempty",)},
}
ADD = {
    "pick-up": lambda x: {("holding", x)},
    "put-down": lambda x: {("clear", x), ("handempty",), ("ontable", x)},
    "stack": lambda x, y: {("clear", x), ("handempty",), ("on", x, y)},
    "unstack": lambda x, y: {("holding", x), ("clear", y)},
}
DEL = {
    "pick-up": lambda x: {("ontable", x), ("clear", x), ("handempty",)},
    "put-down": lambda x: {("holding", x)},
    "stack": lambda x, y: {("holding", x), ("clear", y)},
    "unstack": lambda x, y: {("clear", x), ("handempty",), ("on", x, y)},
}


def replay(plan, init, goal_facts):
    state = {tuple(str(a).lower() for a in f) for f in init}
    for step in plan:
        pre = PRE[step.name](*step.args)
        assert pre <= state, f"{step} not applicable"
        state = (state - DEL[step.name](*step.args)) | ADD[step.name](*step.args)
    assert goal_facts <= state


@pytest.mark.parametrize("algorithm", ["incremental", "focused"])
def test_blocksworld_without_streams_is_solved_and_replays(algorithm):
    goal = ("and", ("on", "a", "b"), ("on", "b", "c"))
    problem = PDDLProblem(BLOCKS, {}, None, {}, INIT, goal)
    solution = solve(problem, algorithm, max_time=30)
    assert solution.stats.status is Status.SOLVED
    replay(solution.plan, INIT, {("on", "a", "b"), ("on", "b", "c")})
    assert solution.cost == len(solution.plan)
    assert ("on", "c", "a") in solution.certificate


@pytest.mark.parametrize("algorithm", ["incremental", "focused"])
def test_unsolvable_problem_returns_no_plan_with_status(algorithm):
    goal = ("and", ("on", "a", "b"), ("on", "b", "a"))
    solution = solve(PDDLProblem(BLOCKS, {}, None, {}, INIT, goal), algorithm, max_time=30)
    assert solution.plan is None
    assert solution.stats.status is Status.UNSOLVABLE


def test_goal_true_initially_gives_empty_plan():
    solution = solve(PDDLProblem(BLOCKS, {}, None, {}, INIT, ("on", "c", "a")), "focused")
    assert solution.plan == []
