"""PDDLStream's names and shapes: a run.py written for PDDLStream ports by changing imports.

Each problem is of the shape of one of PDDLStream's examples (blocksworld from PDDL files,
streams with no inputs, a stream that sees the state through :fluents, an ADL precondition),
and each plan is replayed by a checker written here, independent of the planner.
"""

import io
import math

import pytest

from afford.planner import (
    TOTAL_COST,
    WILD,
    And,
    Equal,
    Exists,
    FunctionInfo,
    Not,
    Or,
    Output,
    PDDLProblem,
    PlanConstraints,
    PlannerError,
    Status,
    StreamInfo,
    create_parser,
    defer_shared,
    defer_unique,
    empty_test,
    from_constant,
    from_gen_fn,
    from_list_fn,
    from_test,
    get_cost_scale,
    get_defer_all_unbound,
    get_defer_any_unbound,
    never_defer,
    print_solution,
    solve,
    solve_adaptive,
    solve_focused,
    solve_from_pddl,
    solve_incremental,
    universe_test,
)
from afford.planner.engine import Engine
from afford.planner.problem import compile_problem
from afford.planner.solution import Stats
from tests.planner.test_plain_pddl import BLOCKS, INIT, replay

BLOCKS_PROBLEM = """
(define (problem three) (:domain blocksworld)
  (:objects a b c)
  (:init (clear c) (on c a) (ontable a) (clear b) (ontable b) (handempty))
  (:goal (and (on a b) (on b c))))
"""


def test_every_pddlstream_name_is_importable_and_builds_what_pddlstream_builds():
    assert And(("a",), ("b",)) == ("and", ("a",), ("b",))
    assert Or(("a",)) == ("or", ("a",)) and Not(("a",)) == ("not", ("a",))
    assert Exists(["?x"], ("P", "?x")) == ("exists", ("?x",), ("P", "?x"))
    assert Equal(("Cost",), 3) == ("=", ("Cost",), 3)
    assert Output(1, 2) == (1, 2) and TOTAL_COST == "total-cost" and WILD == "*"
    assert get_cost_scale() == 1000.0
    assert StreamInfo(p_success=0.5, eager=True).options["p_success"] == 0.5
    assert isinstance(FunctionInfo(opt_fn=None), StreamInfo)
    assert never_defer() is False and defer_unique(None) and defer_shared(None)
    assert get_defer_all_unbound("?x")() and get_defer_any_unbound("?x")()
    assert PlanConstraints().empty and not PlanConstraints(skeletons=[[("move", WILD)]]).empty
    args = create_parser().parse_args(["-a", "incremental", "-u"])
    assert args.algorithm == "incremental" and args.unit and not hasattr(args, "max_time")  # -t is the example's own


def test_solution_and_problem_unpack_like_pddlstream_tuples():
    problem = PDDLProblem(BLOCKS, {}, None, {}, INIT, ("on", "a", "b"))
    domain, constants, stream_pddl, stream_map, init, goal = problem
    assert domain is BLOCKS and stream_pddl is None and goal == ("on", "a", "b")
    solution = solve_focused(problem, max_time=30)
    plan, cost, certificate = solution
    assert plan == solution.plan and cost == len(plan) and certificate == solution.certificate
    replay(plan, INIT, {("on", "a", "b")})
    out = io.StringIO()
    print_solution(solution, file=out)
    assert out.getvalue().startswith("Solved: True") and f"Length: {len(plan)}" in out.getvalue()


def test_solve_from_pddl_reads_a_problem_file_and_returns_plan_and_cost():
    plan, cost = solve_from_pddl(BLOCKS, BLOCKS_PROBLEM, planner="ff-astar", max_planner_time=10, debug=False)
    replay(plan, INIT, {("on", "a", "b"), ("on", "b", "c")})
    assert cost == len(plan)


def test_pddlstream_keywords_are_accepted_and_unknown_ones_named():
    problem = PDDLProblem(BLOCKS, {}, None, {}, INIT, ("on", "a", "b"))
    solution = solve_incremental(problem, stream_info={}, constraints=PlanConstraints(), unit_costs=True,
                                 success_cost=math.inf, max_time=math.inf, max_iterations=math.inf,
                                 max_planner_time=5, initial_complexity=0, verbose=False,
                                 planner="ff-astar")  # fmt: skip
    assert solution.stats.status is Status.SOLVED
    with pytest.raises(PlannerError, match="max_wibble"):
        solve(problem, max_wibble=3)
    with pytest.raises(PlannerError, match="groups"):
        solve(problem, constraints=PlanConstraints(groups={"?b": ["a", "b"]}))
    with pytest.raises(PlannerError, match="takes 1 argument"):
        solve(problem, constraints=PlanConstraints(skeletons=[[("pick-up", [WILD, WILD])]]))
    with pytest.raises(PlannerError, match="wibble"):
        solve(problem, "wibble")
    plan, cost, _ = solve_adaptive(problem, max_time=60)
    replay(plan, INIT, {("on", "a", "b")})


# -- a stream with no inputs (PDDLStream: a sampler of goal configurations) -------------------
LINE = """
(define (domain line)
  (:requirements :strips)
  (:predicates (Conf ?q) (Goal ?q) (At ?q) (Free))
  (:action move :parameters (?q1 ?q2)
    :precondition (and (Conf ?q1) (Conf ?q2) (At ?q1))
    :effect (and (At ?q2) (not (At ?q1)))))
"""
SOURCE_STREAMS = """
(define (stream line)
  (:stream sample-goal :outputs (?q) :certified (and (Conf ?q) (Goal ?q))))
"""


@pytest.mark.parametrize("algorithm", ["incremental", "focused"])
def test_a_stream_with_no_inputs_is_called(algorithm):
    calls = []

    def sample_goal():
        for q in (7.5, 8.0):
            calls.append(q)
            yield (q,)

    problem = PDDLProblem(LINE, {}, SOURCE_STREAMS, {"sample-goal": from_gen_fn(sample_goal)},
                          [("Conf", 0.0), ("At", 0.0)], Exists(["?q"], And(("Goal", "?q"), ("At", "?q"))))  # fmt: skip
    solution = solve(problem, algorithm, max_time=30)
    assert solution.stats.status is Status.SOLVED
    assert calls, "the stream with no inputs was never called"
    (step,) = solution.plan
    assert step.name == "move" and step.args[0] == 0.0 and step.args[1] in calls


def test_from_constant_and_the_universal_tests_behave_as_in_pddlstream():
    assert list(from_constant((1, 2)).calls((5,))) == [[(1, 2)]]
    assert list(from_test(universe_test).calls((1,))) == [[()]] and list(from_test(empty_test).calls((1,))) == [[]]
    assert list(from_list_fn(lambda x: [(x,), (x + 1,)]).calls((1,))) == [[(1,), (2,)]]


# -- :fluents (PDDLStream's examples/fluent): the stream sees the state of the step that uses it
DOOR = """
(define (domain door)
  (:requirements :strips :negative-preconditions)
  (:constants hall)
  (:predicates (Room ?r) (Path ?a ?t ?b) (Traj ?t) (In ?r) (Closed ?d) (Door ?d) (Opened ?d))
  (:action open :parameters (?d) :precondition (and (Door ?d) (Closed ?d) (In hall))
    :effect (and (not (Closed ?d)) (Opened ?d)))
  (:action go :parameters (?a ?t ?b)
    :precondition (and (Path ?a ?t ?b) (In ?a)) :effect (and (In ?b) (not (In ?a)))))
"""
DOOR_STREAMS = """
(define (stream door)
  (:stream find-path :inputs (?a ?b) :domain (and (Room ?a) (Room ?b))
    :fluents (Closed) :outputs (?t) :certified (and (Traj ?t) (Path ?a ?t ?b))))
"""


def test_a_fluent_stream_sees_the_state_of_the_step_that_uses_it():
    seen = []

    def find_path(a, b, fluents=()):
        seen.append(tuple(sorted(fluents)))
        closed = any(f[0].lower() == "closed" for f in fluents)
        yield (f"{a}->{b} {'around' if closed else 'through the door'}",)

    init = [("Room", "hall"), ("Room", "kitchen"), ("In", "hall"), ("Door", "d1"), ("Closed", "d1")]
    goal = And(("In", "kitchen"), ("Opened", "d1"))  # the door opens from the hall only: open, then go
    problem = PDDLProblem(DOOR, {}, DOOR_STREAMS, {"find-path": from_gen_fn(find_path)}, init, goal)
    solution = solve(problem, "focused", max_time=30)
    assert solution.stats.status is Status.SOLVED
    names = [(a.name, a.args) for a in solution.plan]
    assert names == [("open", ("d1",)), ("go", ("hall", "hall->kitchen through the door", "kitchen"))]
    assert () in seen  # called with the state after the door opened (no Closed fact)


def test_fluents_on_a_predicate_no_action_changes_is_an_error():
    streams = DOOR_STREAMS.replace(":fluents (Closed)", ":fluents (Room)")
    problem = PDDLProblem(DOOR, {}, streams, {"find-path": from_gen_fn(lambda a, b: iter(()))}, [], ("In", "x"))
    with pytest.raises(PlannerError, match="Room"):
        solve(problem)


# -- ADL (PDDLStream's examples/advanced/adl): a forall/imply precondition names its culprits --
ADL = """
(define (domain adl)
  (:requirements :strips :adl)
  (:predicates (Block ?b) (Region ?r) (On ?b ?r) (Dirty ?r) (Done))
  (:action finish :parameters ()
    :precondition (forall (?b ?r) (imply (and (Block ?b) (On ?b ?r)) (not (Dirty ?r))))
    :effect (Done)))
"""


def test_a_failing_forall_imply_precondition_names_its_culprit_facts():
    init = [("Block", "b1"), ("Block", "b2"), ("Region", "r1"), ("Region", "r2"),
            ("On", "b1", "r1"), ("On", "b2", "r2"), ("Dirty", "r2")]  # fmt: skip
    task = compile_problem(PDDLProblem(ADL, {}, None, {}, init, ("Done",)))
    engine = Engine(task, None, math.inf, Stats())
    check = engine.check_plan([("finish", ())], engine.real, lazy_tests=False)
    assert not check.ok and check.failed_step == 0
    culprits = {f.pddl() for f in check.culprits}
    assert "(on b2 r2)" in culprits and "(on b1 r1)" not in culprits
