"""What the focused algorithm does after a stream or a bound step fails (Task 2's searches)."""

from __future__ import annotations

import time

import pytest

from afford.planner import Status, solve
from afford.planner.algorithms import Focused, OptNode
from afford.planner.backend import FastDownward
from afford.planner.engine import Engine
from afford.planner.logic import Fact
from afford.planner.problem import compile_problem
from afford.planner.solution import Stats
from tests.planner.test_speed_focus import _put_problem


def _engine(problem) -> Engine:
    task = compile_problem(problem)
    return Engine(task, FastDownward(), time.monotonic() + 60, Stats(algorithm="focused"))


@pytest.mark.parametrize("resample_real", [True, False])
def test_a_stream_failing_on_a_value_an_earlier_refinement_made_has_that_value_sampled_again(
    monkeypatch, resample_real
):
    """find-slot gives nothing on poses below 3. Pose 0 was made before this evaluation (a
    real value, so the retries for values made in the same evaluation do not apply); with
    ``Focused.resample_real`` its maker is called again (poses 1, 2, 3) and find-slot gives a
    slot for pose 3, which the evaluation maps pose 0 to. Without it, the evaluation fails."""
    monkeypatch.setattr(Focused, "resample_real", resample_real)
    engine = _engine(_put_problem())
    focused = Focused(engine)
    pose_spec, slot_spec = engine.task.streams["sample-pose"], engine.task.streams["find-slot"]
    [(p0,)] = engine.call(engine.instance(pose_spec, ()))
    placeholder = focused.placeholders_for(slot_spec, (p0,), 0)
    node = OptNode(slot_spec, (p0,), placeholder, (Fact("pose", (p0,)),), 0)
    mapping: dict[str, str] = {}
    ok = focused.evaluate([node], mapping)
    value = engine.task.table.value_of
    assert ok is resample_real
    if resample_real:
        assert value(mapping[p0]) == 3 and value(mapping[placeholder[0]]) == 30
        assert engine.stats.streams["sample-pose"].calls == 4
    else:
        assert p0 not in mapping and engine.stats.streams["sample-pose"].calls == 1


def _task2(method: str, seed: int):
    pytest.importorskip("pybullet")
    from afford.benchmarks.planner import task_problem

    return task_problem(2, 20, seed, method, None)


def test_a_plan_blocked_by_an_unseen_value_disables_the_makers_of_the_whole_step(monkeypatch):
    """Task 2 (hand, seed 1, 20 extra objects): the first optimistic plan walks from the start
    to a pick position of the target, through the blocker, which is outside the first focus.
    With ``Focused.blame_unseen`` the makers of every value of that move (the motion and the
    target's pick position) stop offering new values, so the next plans use the blocker instead
    of trying one more pick position behind it: 4 searches instead of 5, a 6-step plan either way
    (the last search proves it optimal over the sampled values)."""
    runs = {}
    for blame in (True, False):
        monkeypatch.setattr(Focused, "blame_unseen", blame)
        solution = solve(_task2("hand", 1), "focused", max_time=60)
        assert solution.stats.status is Status.SOLVED
        assert [a.name for a in solution.plan] == ["move", "pick", "move", "drop", "move", "pick"]
        runs[blame] = solution.stats.search_calls
    assert runs[True] < runs[False]
