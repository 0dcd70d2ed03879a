"""Plans are length-optimal, or cost-optimal where the domain has costs, over the sampled values."""

import pytest

from afford.benchmarks.toys.one_d import check_plan, make_problem, make_world
from afford.planner import PDDLProblem, PDDLSyntaxError, Status, solve, solve_from_pddl
from tests.planner.replay import Replayer


@pytest.mark.parametrize("algorithm", ["incremental", "focused", "adaptive", "binding"])
def test_line_world_needing_eight_steps_returns_eight(algorithm):
    world = make_world()
    solution = solve(make_problem(world), algorithm, max_time=120)
    assert solution.stats.status is Status.SOLVED
    check_plan(world, solution.plan)
    names = [a.name for a in solution.plan]
    assert len(names) == 8 and solution.cost == 8
    assert not any(a == b == "move" for a, b in zip(names, names[1:], strict=False)), names


ROADS = """
(define (domain roads)
  (:requirements :strips :action-costs)
  (:predicates (at ?c) (road ?a ?b))
  (:functions (road-length ?a ?b) - number (total-cost) - number)
  (:action drive :parameters (?a ?b)
    :precondition (and (at ?a) (road ?a ?b))
    :effect (and (at ?b) (not (at ?a)) (increase (total-cost) (road-length ?a ?b)))))
"""
LENGTHS = {("a", "b"): 1, ("b", "c"): 1, ("c", "d"): 1.5, ("a", "d"): 10}


def _road_problem_text() -> str:
    roads = " ".join(f"(road {a} {b}) (= (road-length {a} {b}) {n})" for (a, b), n in LENGTHS.items())
    return f"""(define (problem trip) (:domain roads) (:objects a b c d)
      (:init (at a) {roads} (= (total-cost) 0)) (:goal (at d)) (:metric minimize (total-cost)))"""


def _replay(plan) -> float:
    replayer = Replayer(ROADS, costs=lambda name, args: LENGTHS[tuple(args)])
    init = [("at", "a")] + [("road", a, b) for a, b in LENGTHS]
    return replayer.replay(init, plan, ("at", "d"))


def test_cost_optimal_route_is_longer_but_cheaper_than_the_direct_road():
    plan, cost = solve_from_pddl(ROADS, _road_problem_text())
    assert [a.args for a in plan] == [("a", "b"), ("b", "c"), ("c", "d")]
    assert cost == _replay(plan) == 3.5


def test_unit_costs_take_the_direct_road():
    plan, cost = solve_from_pddl(ROADS, _road_problem_text(), unit_costs=True)
    assert [a.args for a in plan] == [("a", "d")] and cost == 1
    _replay(plan)


@pytest.mark.parametrize("algorithm", ["incremental", "focused"])
def test_equal_facts_give_function_values_in_a_pddlproblem(algorithm):
    from afford.planner import TOTAL_COST, Equal

    init = [("at", "a"), Equal((TOTAL_COST,), 0)]
    init += [f for (a, b), n in LENGTHS.items() for f in (("road", a, b), Equal(("road-length", a, b), n))]
    solution = solve(PDDLProblem(ROADS, {}, None, {}, init, ("at", "d")), algorithm, max_time=60)
    assert solution.cost == _replay(solution.plan) == 3.5


@pytest.mark.parametrize("effect, named", [
    ("(decrease (total-cost) 1)", "decrease"),
    ("(increase (total-cost) (+ 1 2))", "arithmetic"),
    ("(increase (total-cost) -2)", "negative"),
    ("(increase (fuel) 1)", "total-cost"),
])  # fmt: skip
def test_unsupported_numeric_effects_are_named(effect, named):
    domain = ROADS.replace("(increase (total-cost) (road-length ?a ?b))", effect)
    with pytest.raises(PDDLSyntaxError, match=named):
        solve(PDDLProblem(domain, {}, None, {}, [("at", "a")], ("at", "d")), max_time=10)
