"""Fast Downward behind SearchBackend: the in-process translator agrees with the driver."""

import math

import pytest

from afford.planner import BackendError, FastDownward, PDDLProblem, SearchStatus, Status, solve
from afford.planner.backend import translate
from tests.planner.test_plain_pddl import BLOCKS, INIT, replay

PROBLEM = """
(define (problem three) (:domain blocksworld)
  (:objects a b c)
  (:init (clear c) (on c a) (ontable a) (clear b) (ontable b) (handempty))
  (:goal (and (on a b) (on b c))))
"""


def test_in_process_translation_finds_the_same_plan_as_the_driver():
    inside = FastDownward().search(BLOCKS, PROBLEM, time_limit=30)
    driver = FastDownward(in_process=False).search(BLOCKS, PROBLEM, time_limit=30)
    assert inside.status is driver.status is SearchStatus.SOLVED
    assert inside.plan == driver.plan


def test_an_unsolvable_problem_is_reported_unsolvable_in_process():
    unsolvable = PROBLEM.replace("(:goal (and (on a b) (on b c)))", "(:goal (and (on a b) (holding a)))")
    result = FastDownward().search(BLOCKS, unsolvable, time_limit=30)
    assert result.status is SearchStatus.UNSOLVABLE and result.plan is None


def test_the_translator_names_what_it_rejects():
    with pytest.raises(BackendError, match="translator"):
        translate(BLOCKS, PROBLEM.replace("(:objects a b c)", "(:objects a b c) (:bogus)"))


def test_an_infinite_time_limit_reaches_the_search_binary_without_overflow():
    result = FastDownward().search(BLOCKS, PROBLEM, time_limit=math.inf)
    assert result.status is SearchStatus.SOLVED


def test_solve_with_the_driver_backend_still_solves():
    goal = ("and", ("on", "a", "b"), ("on", "b", "c"))
    solution = solve(PDDLProblem(BLOCKS, {}, None, {}, INIT, goal), "focused", max_time=30,
                     backend=FastDownward(in_process=False))  # fmt: skip
    assert solution.stats.status is Status.SOLVED
    replay(solution.plan, INIT, {("on", "a", "b"), ("on", "b", "c")})
