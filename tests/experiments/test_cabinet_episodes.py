"""Tasks 4 and 5 end to end (scene, plan, physics, judgement), on seeds that solve."""

import json
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from afford.cli import app
from afford.experiments import episode
from afford.experiments.types import EpisodeSpec

runner = CliRunner()


PAPER_MODELS = Path(__file__).resolve().parents[2] / "results" / "paper" / "models"


@pytest.fixture(scope="module")
def models(tmp_path_factory):
    """The reference pickup/drop models, and glass-cabinet open/close models learned quickly."""
    from afford.affordances.learning import learn_models
    from afford.config import load_catalogue

    out = tmp_path_factory.mktemp("models")
    for f in PAPER_MODELS.glob("*.*.*"):
        shutil.copy(f, out / f.name)
    learn_models(load_catalogue(), out, types=["glasscabinet"], attempts=300, seed=0, select_trials=30)
    return str(out)


def _steps_in_order(trace):
    steps = [s.action for s in trace.execution.steps]
    assert len(steps) >= 8
    assert steps.index("open") < steps.index("pick-inside") < steps.index("drop")
    assert "close" in steps and steps.index("close") > steps.index("pick-inside")


@pytest.mark.parametrize("method", ["hand", "careful", "learned"])
def test_task4_plans_open_pick_inside_close_and_drop_with_each_method(method, models):
    spec = EpisodeSpec(task=4, distractors=0, method=method, run=2, seed=2,
                       models_dir=models if method == "learned" else None)
    result = episode.play_episode(spec).result
    assert result.failed_action != "plan", result.reason
    words = [s.split()[0] for s in result.plan]  # the whole plan, however far it was executed
    assert len(words) >= 8 and words.index("open") < words.index("pick") < words.index("close")
    assert words[-1] == "drop" and any(s.startswith("open glasscabinet") for s in result.plan)


@pytest.mark.parametrize("distractors,seed", [(0, 2), (20, 0)])
def test_task4_opens_picks_from_inside_closes_and_drops(distractors, seed):
    trace = episode.play_episode(EpisodeSpec(task=4, distractors=distractors, method="careful", run=seed, seed=seed))
    result = trace.result
    assert result.success, result.reason
    steps = [s.action for s in trace.execution.steps]
    assert len(steps) >= 8
    assert steps.index("open") < steps.index("pick-inside") < steps.index("drop")
    assert "close" in steps and steps.index("close") > steps.index("pick-inside")
    assert result.reason.endswith("is closed")


@pytest.mark.parametrize("seed,opened", [(1, "opened 1 of 2"), (2, "opened 3 of 3")])
def test_task5_opens_cabinets_until_it_sees_the_target(seed, opened):
    trace = episode.play_episode(EpisodeSpec(task=5, distractors=0, method="careful", run=seed, seed=seed))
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
