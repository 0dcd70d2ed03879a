import json

import pytest
from typer.testing import CliRunner

from afford.cli import app

runner = CliRunner()

JSON_KEYS = {"task", "seed", "distractors", "method", "success", "plan", "failed_step", "reason",
             "planning_time_s", "execution_time_s"}


def test_plan_json_reports_one_executed_episode():
    result = runner.invoke(app, ["plan", "--task", "1", "--seed", "0", "--json"])
    assert result.exit_code == 0, result.output
    record = json.loads(result.output.strip().splitlines()[-1])
    assert JSON_KEYS <= set(record)
    assert (record["task"], record["seed"], record["method"]) == (1, 0, "hand")
    assert [step.split()[0] for step in record["plan"]] == ["move", "pick", "move", "drop"]
    assert isinstance(record["success"], bool)


def test_plan_prints_each_step_and_writes_a_storyboard(tmp_path):
    out = tmp_path / "story.png"
    result = runner.invoke(app, ["plan", "--task", "2", "--seed", "3", "--render", str(out)])
    assert result.exit_code == 0, result.output
    assert "pick blocker" in result.output
    assert ("SUCCESS" in result.output) or ("FAILURE" in result.output)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("args,message", [
    (["--seed", "0"], "exactly one of --task"),
    (["--task", "9"], "--task must be 1, 2, 3, 4 or 5"),
    (["--task", "1", "--method", "magic"], "--method must be one of"),
    (["--task", "1", "--distractors", "-3"], "--distractors must be 0 or more"),
    (["--task", "1", "--algorithm", "astar"], "--algorithm must be"),
    (["--config", "no/such.yaml"], "no such file"),
    (["--task", "1", "--method", "learned", "--models", "no/such/dir"], "does not exist"),
])
def test_plan_rejects_bad_input_with_one_line(args, message):
    result = runner.invoke(app, ["plan", *args])
    assert result.exit_code == 2
    assert message in result.output
    assert "Traceback" not in result.output


def test_plan_names_the_field_of_a_bad_task_config(tmp_path):
    path = tmp_path / "task.yaml"
    path.write_text("task: 1\nname: x\ntargets: [cube]\ndistractor_types: [cube]\nmax_planning_time: -1\n")
    result = runner.invoke(app, ["plan", "--config", str(path)])
    assert result.exit_code == 2
    assert "max_planning_time" in result.output
