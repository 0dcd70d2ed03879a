import math
import subprocess
import sys
from pathlib import Path

import pytest

from afford.benchmarks.toys.one_d import DOMAIN, STREAMS, make_problem, make_world
from afford.planner import (
    PDDLProblem,
    PDDLSyntaxError,
    PlannerError,
    ProblemError,
    Status,
    StreamBindingError,
    StreamDefinitionError,
    StreamOutputError,
    from_fn,
    from_gen_fn,
    from_test,
    solve,
)


def _problem(**changes):
    base = make_problem(make_world())
    fields = dict(domain_pddl=base.domain_pddl, constant_map={}, stream_pddl=base.stream_pddl,
                  stream_map=dict(base.stream_map), init=list(base.init), goal=base.goal)  # fmt: skip
    fields.update(changes)
    return PDDLProblem(**fields)


def test_errors_share_one_family():
    for cls in (PDDLSyntaxError, ProblemError, StreamBindingError, StreamDefinitionError, StreamOutputError):
        assert issubclass(cls, PlannerError)


def test_stream_without_python_binding_is_named():
    stream_map = dict(make_problem(make_world()).stream_map)
    del stream_map["test-cfree"]
    with pytest.raises(StreamBindingError, match="test-cfree.*no entry in stream_map"):
        solve(_problem(stream_map=stream_map))


def test_stream_map_entry_without_stream_is_named():
    stream_map = dict(make_problem(make_world()).stream_map)
    stream_map["sample-grasp"] = from_fn(lambda b: (1,))
    with pytest.raises(StreamBindingError, match="sample-grasp.*match no"):
        solve(_problem(stream_map=stream_map))


def test_uncertified_output_is_named():
    bad = STREAMS.replace(":certified (and (Kin ?b ?p ?q) (Conf ?q))", ":certified (Kin ?b ?p ?p)")
    with pytest.raises(StreamDefinitionError, match=r"inverse-kinematics.*\?q are not mentioned in :certified"):
        solve(_problem(stream_pddl=bad))


def test_malformed_domain_file_is_named_with_its_line(tmp_path):
    path = tmp_path / "domain.pddl"
    lines = DOMAIN.splitlines()
    idx = next(i for i, line in enumerate(lines) if ":action pick" in line)
    lines[idx] = lines[idx].replace(":action pick", ":acton pick")
    path.write_text("\n".join(lines))
    with pytest.raises(PDDLSyntaxError) as info:
        solve(_problem(domain_pddl=path))
    assert str(path) in str(info.value) and f":{idx + 1}:" in str(info.value)
    assert ":acton" in str(info.value)


def test_unbalanced_parenthesis_names_the_opening_line(tmp_path):
    path = tmp_path / "stream.pddl"
    path.write_text(STREAMS.rstrip()[:-1])
    with pytest.raises(PDDLSyntaxError, match=r"stream.pddl:2: missing '\)'"):
        solve(_problem(stream_pddl=path))


def test_undeclared_predicate_in_domain_names_it():
    bad = DOMAIN.replace("(AtConf ?q1))", "(AtKonf ?q1))")
    with pytest.raises(PDDLSyntaxError, match="undeclared predicate 'atkonf'"):
        solve(_problem(domain_pddl=bad))


def test_generator_yielding_wrong_number_of_outputs_is_named():
    stream_map = dict(make_problem(make_world()).stream_map)
    stream_map["sample-pose"] = from_gen_fn(lambda b, r: iter([(1.0, 2.0)]))
    with pytest.raises(StreamOutputError, match=r"sample-pose.*1 output.*produced 2 value"):
        solve(_problem(stream_map=stream_map), "incremental")


def test_init_fact_with_undeclared_predicate_is_named():
    with pytest.raises(ProblemError, match=r"init: fact \(AtPlace target 0.0\).*undeclared predicate"):
        solve(_problem(init=[*make_problem(make_world()).init, ("AtPlace", "target", 0.0)]))


def test_goal_fact_with_wrong_arity_is_named():
    with pytest.raises(ProblemError, match=r"goal: fact \(In target\) has 1 argument.*takes 2"):
        solve(_problem(goal=("and", ("In", "target"))))


def test_goal_no_action_or_stream_can_produce_is_reported_by_status():
    solution = solve(_problem(goal=("and", ("Block", "ghost"))))
    assert solution.plan is None and math.isinf(solution.cost)
    assert solution.stats.status is Status.UNREACHABLE
    assert "(Block ghost)" in solution.stats.message and "no action adds" in solution.stats.message


def test_type_mismatch_in_typed_domain_is_named():
    typed = """(define (domain typed) (:requirements :strips :typing)
      (:types block place - object)
      (:predicates (at ?b - block ?p - place) (free ?p - place))
      (:action go :parameters (?b - block ?from ?to - place)
        :precondition (and (at ?b ?from) (free ?to)) :effect (and (at ?b ?to) (not (at ?b ?from)))))"""
    init = [("at", "b1", "p1"), ("free", "p2"), ("free", "b1")]
    with pytest.raises(ProblemError, match="'block' and as 'place'|'place' and as 'block'"):
        solve(PDDLProblem(typed, {}, None, {}, init, ("at", "b1", "p2")))
    ok = solve(PDDLProblem(typed, {}, None, {}, init[:2], ("at", "b1", "p2")))
    assert [a.name for a in ok.plan] == ["go"]


def test_unknown_algorithm_and_planner_are_named():
    with pytest.raises(PlannerError, match="unknown algorithm 'adaptiv'"):
        solve(_problem(), "adaptiv")
    with pytest.raises(PlannerError, match="unknown planner 'lama'"):
        solve(_problem(), planner="lama")


def test_bare_function_in_stream_map_is_rejected():
    stream_map = dict(make_problem(make_world()).stream_map)
    stream_map["test-cfree"] = lambda *a: True
    with pytest.raises(StreamBindingError, match="from_test"):
        solve(_problem(stream_map=stream_map))
    assert from_test  # the adapter the message points to


def test_planner_import_is_pure():
    code = "import sys, afford.planner; print([m for m in ('pybullet', 'typer', 'yaml') if m in sys.modules])"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         cwd=Path(__file__).resolve().parents[2])  # fmt: skip
    assert out.stdout.strip() == "[]"
