"""PDDLStream's advanced/adl shape ported to afford: or / imply / exists / forall over facts
that streams certify, plans replayed by the independent checker; effects afford does not
support are refused by name."""

import pytest

from afford.planner import PDDLProblem, PDDLSyntaxError, Status, solve
from tests.planner.examples.adl.run import DOMAIN_PDDL, main, opens
from tests.planner.replay import Replayer

ALGORITHMS = ["incremental", "focused", "adaptive", "binding"]


def replay(problem, plan) -> float:
    def oracle(pred, args):
        if pred == "key":
            return isinstance(args[0], tuple) and args[0][0] == "key"
        if pred == "opens":
            return opens(*args)
        raise AssertionError(pred)

    return Replayer(DOMAIN_PDDL, oracle=oracle, oracle_predicates=("key", "opens")).replay(
        problem.init, plan, problem.goal)


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_every_lock_is_opened_with_a_key_cut_for_it_before_passing(algorithm):
    problem, solution = main(["-a", algorithm, "-t", "120"])
    assert solution.stats.status is Status.SOLVED
    assert replay(problem, solution.plan) == len(solution.plan) == 6  # 2 takes, 2 unlocks, disarm, pass
    assert solution.plan[-1].name == "pass"
    assert sorted(a.args[0] for a in solution.plan if a.name == "unlock") == ["back", "front"]


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_a_master_key_in_the_init_opens_every_lock_without_cutting(algorithm):
    problem, solution = main(["-a", algorithm, "-t", "120"], master=True, armed=False)
    assert solution.stats.status is Status.SOLVED
    assert replay(problem, solution.plan) == len(solution.plan) == 4  # take, 2 unlocks, pass
    assert {a.args[0] for a in solution.plan if a.name == "take"} == {("key", "master")}


def test_an_imply_whose_condition_is_false_holds_without_its_consequence():
    domain = DOMAIN_PDDL.replace("(forall (?l) (imply (Lock ?l) (Open ?l)))", "(imply (Armed) (Answered))")
    problem = PDDLProblem(domain, {}, None, {}, [("Lock", "front")], ("Through",))
    solution = solve(problem, "focused", max_time=60)
    assert [a.name for a in solution.plan] == ["pass"]
    Replayer(domain).replay(problem.init, solution.plan, problem.goal)


@pytest.mark.parametrize("effect", [
    "(when (Armed) (Answered))",
    "(forall (?l) (when (Lock ?l) (Open ?l)))",
])  # fmt: skip
def test_conditional_and_universal_effects_are_refused_by_name(effect):
    domain = DOMAIN_PDDL.replace(":effect (not (Armed)))", f":effect (and (not (Armed)) {effect}))")
    head = effect[1:].split()[0]
    with pytest.raises(PDDLSyntaxError, match=f"'{head}' effects are not supported"):
        solve(PDDLProblem(domain, {}, None, {}, [("Armed",)], ("Through",)), "focused", max_time=10)
