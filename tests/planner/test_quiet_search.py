"""The search binary runs silenced (``FastDownward(quiet=True)``, the default): the same plans
and statuses as at its default verbosity, with less logged."""

from __future__ import annotations

import re

import pytest

from afford.planner import BackendError, FastDownward, SearchStatus
from afford.planner.backend import SEARCH_CONFIGS, silenced
from tests.planner.test_backend import PROBLEM
from tests.planner.test_plain_pddl import BLOCKS
from tests.planner.test_speed_translate import DOMAIN, problem

CASES = [
    (BLOCKS, PROBLEM),  # solved
    (BLOCKS, PROBLEM.replace("(:goal (and (on a b) (on b c)))", "(:goal (and (on a b) (holding a)))")),  # unsolvable
    (DOMAIN, problem(6)),  # axioms: lmcut rejects them
]


def test_every_plugin_that_logs_gets_verbosity_silent_and_nothing_else_changes():
    assert silenced("astar(blind())") == "astar(blind(verbosity=silent),verbosity=silent)"
    assert silenced("astar(lmcut(),bound=9)") == "astar(lmcut(verbosity=silent),bound=9,verbosity=silent)"
    assert silenced("let(h,ff(),lazy_greedy([h],preferred=[h]))") == (
        "let(h,ff(verbosity=silent),lazy_greedy([h],preferred=[h],verbosity=silent))")  # fmt: skip
    for config in SEARCH_CONFIGS.values():
        quiet = silenced(config)
        assert quiet.replace(",verbosity=silent", "").replace("verbosity=silent", "") == config
        assert quiet.count("verbosity=silent") == len(re.findall(r"\b(\w+)\(", quiet)) - quiet.count("let(")
    with pytest.raises(BackendError, match="unbalanced"):
        silenced("astar(blind()")


@pytest.mark.parametrize("planner", [*SEARCH_CONFIGS, "optimal"])
def test_a_silenced_search_gives_the_plan_and_status_of_a_logging_one(planner, monkeypatch):
    outputs = {}
    original = FastDownward._run

    def run(self, cmd, *args, **kwargs):
        outputs[self.quiet] = cmd
        return original(self, cmd, *args, **kwargs)

    monkeypatch.setattr(FastDownward, "_run", run)
    for domain, task in CASES:
        answers = {}
        for quiet in (False, True):
            try:
                result = FastDownward(planner=planner, quiet=quiet).search(domain, task, time_limit=30)
                answers[quiet] = (result.status, result.plan)
            except BackendError as exc:  # lmcut on axioms: the same rejection both ways
                answers[quiet] = ("error", str(exc).splitlines()[0])
        assert answers[True] == answers[False]
        assert "verbosity=silent" in outputs[True][2] and "verbosity" not in outputs[False][2]


def test_a_silenced_bounded_astar_still_respects_its_bound():
    for quiet in (False, True):  # the optimal plan has 6 steps; a bound admits plans that cost less
        within = FastDownward(planner="astar-blind", cost_bound=7, quiet=quiet).search(BLOCKS, PROBLEM, time_limit=30)
        assert within.status is SearchStatus.SOLVED and len(within.plan) == 6
        tight = FastDownward(planner="astar-blind", cost_bound=6, quiet=quiet).search(BLOCKS, PROBLEM, time_limit=30)
        assert tight.status is SearchStatus.UNSOLVABLE
