"""`replan` as an experiment setting: validated, passed to every episode, part of what resumes."""

import json

import pytest
from typer.testing import CliRunner

from afford.cli import app
from afford.experiments.config import ExperimentConfig
from afford.experiments.sweep import RunDirError, check_run_dir, plan_episodes, run_sweep

from . import fakes


def _config(**kw) -> ExperimentConfig:
    base = {"name": "t", "tasks": [1], "distractors": [0], "runs": 1, "max_planning_time": 1.0,
            "episode_timeout": 20.0, "workers": 1}
    return ExperimentConfig(**(base | kw))


def test_every_episode_gets_the_configs_replans():
    assert {s.replan for s in plan_episodes(_config(replan=2))} == {2}
    assert {s.replan for s in plan_episodes(_config())} == {0}
    with pytest.raises(ValueError, match="replan"):
        _config(replan=-1)


def test_a_run_dir_recorded_with_another_replan_is_not_resumed(tmp_path):
    out = tmp_path / "run"
    run_sweep(_config(), out, episode_fn=fakes.seeded, progress=False)
    with pytest.raises(RunDirError, match="replan"):
        check_run_dir(_config(replan=1), out)


def test_a_run_dir_recorded_before_replanning_existed_resumes_without_it(tmp_path):
    out = tmp_path / "run"
    run_sweep(_config(), out, episode_fn=fakes.seeded, progress=False)
    record = json.loads((out / "run.json").read_text())
    del record["config"]["replan"]
    (out / "run.json").write_text(json.dumps(record))
    check_run_dir(_config(), out)  # no RunDirError


@pytest.mark.parametrize("command", [["plan", "--task", "1"], ["evaluate"]])
def test_a_negative_replan_flag_exits_2(command):
    result = CliRunner().invoke(app, [*command, "--replan", "-1"])
    assert result.exit_code == 2 and "--replan" in result.output
