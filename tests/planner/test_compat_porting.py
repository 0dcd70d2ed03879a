"""What a PDDLStream example's run.py needs beyond the language, so that it ports by changing its
import lines only: (:rule ...), several stream files, stream-only predicates, helpers in
stream_map, actions that unpack, PDDLStream's parser and its small utilities."""

import logging

import numpy as np
import pytest

from afford.planner import (
    FOCUSED_ALGORITHMS,
    OptimizerOutput,
    PDDLProblem,
    PlannerError,
    Profiler,
    StreamDefinitionError,
    compute_duration,
    create_parser,
    from_fn,
    from_gen_fn,
    get_end,
    get_file_path,
    implies,
    inclusive_range,
    outputs_from_boolean,
    partition_facts,
    read,
    retime_plan,
    solve,
    sorted_str_from_list,
    str_eq,
    str_from_object,
)
from tests.planner.replay import Replayer

DOMAIN = """
(define (domain hop)
  (:predicates (Conf ?q) (Kin ?q ?p) (Pose ?p) (AtConf ?q) (Visited ?p))
  (:action hop :parameters (?q1 ?q2 ?p)
    :precondition (and (Conf ?q1) (Conf ?q2) (Kin ?q2 ?p) (AtConf ?q1))
    :effect (and (AtConf ?q2) (not (AtConf ?q1)) (Visited ?p))))
"""
# inverse-kinematics certifies only Kin; the rule makes its q a Conf, as in PDDLStream's discrete_tamp
STREAMS = """
(define (stream hop)
  (:rule :inputs (?q ?p) :domain (Kin ?q ?p) :certified (and (Conf ?q) (Pose ?p)))
  (:stream inverse-kinematics :inputs (?p) :domain (Target ?p) :outputs (?q) :certified (Kin ?q ?p)))
"""
ALGORITHMS = ["incremental", "focused", "adaptive", "binding"]


def hop_problem(stream_pddl=STREAMS, **extra_map) -> PDDLProblem:
    stream_map = {"inverse-kinematics": from_fn(lambda p: (p + 10,)), **extra_map}
    init = [("Conf", 0), ("AtConf", 0), ("Target", 3)]
    return PDDLProblem(DOMAIN, {}, stream_pddl, stream_map, init, ("Visited", 3))


def replay(problem, plan):
    def oracle(pred, args):
        return {"kin": lambda q, p: q == p + 10, "conf": lambda q: True, "pose": lambda p: True}[pred](*args)

    return Replayer(DOMAIN, oracle=oracle, oracle_predicates=("kin", "conf", "pose")).replay(
        problem.init, plan, problem.goal)


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_a_rule_certifies_its_facts_wherever_its_domain_fact_is_certified(algorithm):
    problem = hop_problem()
    solution = solve(problem, algorithm, max_time=60)
    assert [tuple(a) for a in solution.plan] == [("hop", (0, 13, 3))]
    replay(problem, solution.plan)


def test_without_the_rule_the_configuration_is_never_a_conf():
    no_rule = STREAMS.replace("(:rule :inputs (?q ?p) :domain (Kin ?q ?p) :certified (and (Conf ?q) (Pose ?p)))", "")
    solution = solve(hop_problem(no_rule), "incremental", max_time=30, max_iterations=3)
    assert solution.plan is None


def test_a_rule_applies_to_init_facts():
    streams = "(define (stream s) (:rule :inputs (?q ?p) :domain (Kin ?q ?p) :certified (Conf ?q)))"
    problem = PDDLProblem(DOMAIN, {}, streams, {}, [("Conf", 0), ("AtConf", 0), ("Kin", 5, 2)], ("Visited", 2))
    assert [tuple(a) for a in solve(problem, "focused", max_time=30).plan] == [("hop", (0, 5, 2))]


def test_a_rule_over_two_facts_is_refused_by_name():
    streams = STREAMS.replace(":domain (Kin ?q ?p)", ":domain (and (Kin ?q ?p) (Target ?p))")
    with pytest.raises(StreamDefinitionError, match="rule.*one fact"):
        solve(hop_problem(streams), "focused", max_time=10)


def test_streams_may_come_in_several_files():
    rule, stream = STREAMS.split("\n  (:stream")
    files = [rule + ")", "(define (stream more)\n  (:stream" + stream]
    solution = solve(hop_problem(files), "focused", max_time=30)
    assert [a.name for a in solution.plan] == ["hop"]


def test_a_plain_helper_in_stream_map_is_logged_and_unused(caplog):
    with caplog.at_level(logging.INFO, logger="afford.planner"):
        solution = solve(hop_problem(collision=lambda a, b: False), "focused", max_time=30)
    assert solution.plan is not None and "stream_map['collision'] matches no" in caplog.text


def test_a_wrapped_stream_that_no_declaration_names_is_still_an_error():
    from afford.planner import StreamBindingError

    with pytest.raises(StreamBindingError, match="sample-grasp"):
        solve(hop_problem(**{"sample-grasp": from_gen_fn(lambda: iter(()))}), "focused", max_time=10)


def test_actions_unpack_as_name_and_args_and_solve_accepts_hierarchy():
    solution = solve(hop_problem(), "adaptive", max_time=30, hierarchy=[], debug=False)
    ((name, args),) = solution.plan
    assert name == "hop" and args == (0, 13, 3)


def test_the_parser_has_only_pddlstreams_options_so_examples_can_add_their_own():
    parser = create_parser()
    for flag in ("-t", "-c", "-d", "-v", "-n", "-p"):
        parser.add_argument(flag)
    args = parser.parse_args(["-a", "binding", "-t", "5"])
    assert args.algorithm == "binding" and args.t == "5" and args.unit is False
    assert create_parser().parse_args([]).algorithm == "adaptive"
    with pytest.raises(SystemExit):
        create_parser().parse_args(["-a", "lazy"])


def test_the_small_utilities_behave_as_the_examples_use_them(tmp_path):
    assert set(FOCUSED_ALGORITHMS) == {"focused", "binding", "adaptive"}
    (tmp_path / "d.pddl").write_text("(define)")
    assert read(get_file_path(str(tmp_path / "run.py"), "d.pddl")) == "(define)"
    assert implies(False, False) and not implies(True, False) and str_eq("AB", "ab") and not str_eq("AB", "ab", False)
    assert inclusive_range(0, 1, 0.5) == [0.0, 0.5, 1.0] and inclusive_range(0, 1, 0.4)[-1] == 1.0
    assert outputs_from_boolean(True) == () and outputs_from_boolean(False) is None
    assert str_from_object({"b": {2, 1}, "a": (1, [2])}) == "{a: (1, [2]), b: {1, 2}}"
    assert sorted_str_from_list(["b", "a"]) == "[a, b]"
    plan = retime_plan([("move", (1, 2)), ("pick", ("b",))], duration=2)
    assert [(a.name, a.start) for a in plan] == [("move", 0), ("pick", 2)]
    assert get_end(plan[1]) == 4 and compute_duration(plan) == 4 and retime_plan(None) is None
    with Profiler(field="cumtime", num=3) as profiler:
        np.arange(10).sum()
    assert profiler.profile is not None


def test_pddlstreams_optimizers_are_refused_by_name():
    with pytest.raises(PlannerError, match="optimizers"):
        OptimizerOutput()
    with pytest.raises(PlannerError, match="optimizers"):
        partition_facts([])
