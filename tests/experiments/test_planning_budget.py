"""An episode's planning budget is planner work (Fast Downward calls), so the same spec gives the
same episode on a quiet or a loaded machine, and running out is its own recorded reason."""

import dataclasses
import time

from afford.experiments.episode import run_episode
from afford.experiments.seeds import episode_seed
from afford.experiments.types import TIMING_FIELDS, EpisodeSpec
from afford.planner import backend as backend_module


def _spec(task: int, run: int, **kw) -> EpisodeSpec:
    return EpisodeSpec(task=task, distractors=20, method="hand", run=run,
                       seed=episode_seed(0, task, 20, run), max_planning_time=600.0, **kw)  # fmt: skip


def _outcome(result) -> dict:
    data = result.to_dict()
    return {k: v for k, v in data.items() if k not in TIMING_FIELDS}


def test_episode_is_the_same_when_every_search_is_slower(monkeypatch):
    spec = _spec(2, 1)
    quiet = run_episode(spec)
    search = backend_module.FastDownward.search

    def slow_search(self, *args, **kwargs):
        time.sleep(0.2)  # a loaded machine: every Fast Downward call takes longer
        return search(self, *args, **kwargs)

    monkeypatch.setattr(backend_module.FastDownward, "search", slow_search)
    loaded = run_episode(spec)
    assert _outcome(loaded) == _outcome(quiet)
    assert loaded.planning_time_s > quiet.planning_time_s


def test_running_out_of_searches_is_recorded_as_budget_exhausted():
    # task 2 with 20 extra objects needs more than one optimistic plan: one search is too few
    result = run_episode(dataclasses.replace(_spec(2, 1), max_search_calls=1))
    assert not result.success
    assert result.search_calls == 1
    assert result.failed_action == "plan"
    assert "budget exhausted" in result.reason
    assert result.max_search_calls == 1
