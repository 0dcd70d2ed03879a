"""Tasks 4 and 5 end to end (scene, plan, physics, judgement), on seeds that solve."""

import json

import pytest
from typer.testing import CliRunner

from afford.cli import app
from afford.experiments import episode
from afford.experiments.types import EpisodeSpec

runner = CliRunner()


@pytest.mark.parametrize("distractors", [0, 20])
def test_task4_opens_picks_from_inside_closes_and_drops(distractors):
    trace = episode.play_episode(EpisodeSpec(task=4, distractors=distractors, method="hand", run=2, seed=2))
    result = trace.result
    assert result.success, result.reason
    steps = [s.action for s in trace.execution.steps]
    assert len(steps) >= 8
    assert steps.index("open") < steps.index("pick-inside") < steps.index("drop")
    assert "close" in steps and steps.index("close") > steps.index("pick-inside")
    assert result.reason.endswith("is closed")


@pytest.mark.parametrize("seed,opened", [(1, "opened 1 of 2"), (2, "opened 3 of 3")])
def test_task5_opens_cabinets_until_it_sees_the_target(seed, opened):
    trace = episode.play_episode(EpisodeSpec(task=5, distractors=0, method="hand", run=seed, seed=seed))
    result = trace.result
    assert result.success, result.reason
    steps = [s.action for s in trace.execution.steps]
    assert steps[-1] == "pick-inside" and steps.count("open") == int(opened.split()[1])
    assert opened in result.reason


def test_plan_renders_task4_with_the_door_opening(tmp_path):
    out = tmp_path / "story.png"
    result = runner.invoke(app, ["plan", "--task", "4", "--seed", "2", "--render", str(out), "--json"])
    assert result.exit_code == 0, result.output
    record = json.loads(result.output.strip().splitlines()[-1])
    assert [s.split()[0] for s in record["plan"]][:2] == ["move", "open"]
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
