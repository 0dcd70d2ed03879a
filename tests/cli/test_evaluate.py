"""`afford evaluate` in-process, with a fake episode function and a fake `ensure_models`."""

import importlib
import json
import os
import sys
import types
from pathlib import Path

import pytest
from typer.testing import CliRunner

from afford.cli import app
from afford.experiments import sweep

REPO = Path(__file__).resolve().parents[2]
runner = CliRunner()

SMALL = """\
name: small
tasks: [1, 2]
distractors: [0]
methods: [hand, learned]
runs: 2
seed: 3
max_planning_time: 1.0
episode_timeout: 20.0
workers: 2
"""


@pytest.fixture
def fakes(monkeypatch):
    """Episodes from tests/experiments/fakes.py (importable by worker processes)."""
    monkeypatch.syspath_prepend(str(REPO))
    module = importlib.import_module("tests.experiments.fakes")
    monkeypatch.setattr(sweep, "default_episode_fn", lambda: module.seeded)
    return module


@pytest.fixture
def models(monkeypatch, tmp_path):
    """A stand-in for afford.affordances.models.ensure_models that records its calls."""
    calls = []
    models_dir = tmp_path / "models"

    def ensure_models(path, *, console=None):
        calls.append(path)
        models_dir.mkdir(exist_ok=True)
        return Path(path) if path is not None else models_dir

    fake = types.ModuleType("afford.affordances.models")
    fake.ensure_models = ensure_models
    monkeypatch.setitem(sys.modules, "afford.affordances.models", fake)
    return calls


@pytest.fixture
def small(tmp_path) -> Path:
    path = tmp_path / "small.yaml"
    path.write_text(SMALL)
    return path


def test_evaluate_writes_the_run_directory_and_prints_the_table(tmp_path, small, fakes, models):
    out = tmp_path / "run"
    result = runner.invoke(app, ["evaluate", "--config", str(small), "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert "Task 1" in result.output and "Task 2" in result.output
    assert str(out / "table.md") in result.output
    for name in ("episodes.jsonl", "table.csv", "table.md", "failures.csv", "timing.csv",
                 "success.png", "planning_time.png", "config.yaml", "run.json"):  # fmt: skip
        assert (out / name).is_file(), name
    assert len((out / "episodes.jsonl").read_text().splitlines()) == 2 * 1 * 2 * 2
    assert models == [None]  # learned is among the methods: models made sure of first
    episode = json.loads((out / "episodes.jsonl").read_text().splitlines()[0])
    assert episode["models_dir"] == str((tmp_path / "models").resolve())

    again = runner.invoke(app, ["evaluate", "--config", str(small), "--out", str(out)])
    assert again.exit_code == 0
    assert "8 already recorded, 0 run now" in again.output


def test_flags_override_the_config(tmp_path, small, fakes, models):
    out = tmp_path / "run"
    given = tmp_path / "given-models"
    result = runner.invoke(app, ["evaluate", "--config", str(small), "--out", str(out), "--task", "2",
                                 "--runs", "3", "--workers", "1", "--max-planning-time", "0.5",
                                 "--models", str(given)])  # fmt: skip
    assert result.exit_code == 0, result.output
    record = json.loads((out / "run.json").read_text())
    assert record["config"]["tasks"] == [2] and record["config"]["runs"] == 3
    assert record["config"]["workers"] == 1 and record["config"]["max_planning_time"] == 0.5
    assert models == [given]
    episodes = [json.loads(x) for x in (out / "episodes.jsonl").read_text().splitlines()]
    assert len(episodes) == 2 * 3 and {e["task"] for e in episodes} == {2}


def test_hand_only_config_does_not_touch_models(tmp_path, fakes, models):
    path = tmp_path / "hand.yaml"
    path.write_text(SMALL.replace("methods: [hand, learned]", "methods: [hand]"))
    result = runner.invoke(app, ["evaluate", "--config", str(path), "--out", str(tmp_path / "r")])
    assert result.exit_code == 0, result.output
    assert models == []


def _bad_config(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    return path


BAD_CONFIGS = {
    "malformed": ("name: [oops\n", "not valid YAML"),
    "not a mapping": ("- 1\n- 2\n", "expected a mapping"),
    "unknown key": (SMALL + "colour: blue\n", "unknown key"),
    "wrong type": (SMALL.replace("runs: 2", "runs: many"), "runs"),
    "zero count": (SMALL.replace("runs: 2", "runs: 0"), "runs"),
    "negative count": (SMALL.replace("workers: 2", "workers: -2"), "workers"),
}


def _assert_one_line_error(result, needle: str) -> None:
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1, result.output
    assert needle in lines[0]


@pytest.mark.parametrize("case", list(BAD_CONFIGS))
def test_bad_config_exits_2_with_one_line_and_writes_nothing(tmp_path, models, case):
    text, needle = BAD_CONFIGS[case]
    out = tmp_path / "run"
    result = runner.invoke(app, ["evaluate", "--config", str(_bad_config(tmp_path, text)),
                                 "--out", str(out)])  # fmt: skip
    _assert_one_line_error(result, needle)
    assert not out.exists()
    assert models == []


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--config", "no/such/file.yaml"], "no such file"),
        (["--task", "9"], "--task"),
        (["--runs", "0"], "--runs"),
        (["--runs", "-3"], "--runs"),
        (["--workers", "0"], "--workers"),
        (["--max-planning-time", "0"], "--max-planning-time"),
    ],
)
def test_bad_flags_exit_2_with_one_line_and_write_nothing(tmp_path, small, models, args, needle):
    out = tmp_path / "run"
    base = ["evaluate", "--out", str(out)] + (
        [] if "--config" in args else ["--config", str(small)]
    )
    result = runner.invoke(app, base + args)
    _assert_one_line_error(result, needle)
    assert not out.exists()


def test_out_that_is_a_file_exits_2(tmp_path, small, models):
    taken = tmp_path / "taken"
    taken.write_text("keep me")
    result = runner.invoke(app, ["evaluate", "--config", str(small), "--out", str(taken)])
    _assert_one_line_error(result, "not a directory")
    assert taken.read_text() == "keep me"


def test_resume_with_another_seed_is_refused(tmp_path, small, fakes, models):
    out = tmp_path / "run"
    assert (
        runner.invoke(app, ["evaluate", "--config", str(small), "--out", str(out)]).exit_code == 0
    )
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    other = _bad_config(tmp_path, SMALL.replace("seed: 3", "seed: 4"))
    result = runner.invoke(app, ["evaluate", "--config", str(other), "--out", str(out)])
    _assert_one_line_error(result, "seed")
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before


def test_corrupt_models_exit_2(tmp_path, small, monkeypatch):
    from afford.config import ConfigError

    def ensure_models(path, *, console=None):
        raise ConfigError("models/mug-drop.npz: not a model file")

    fake = types.ModuleType("afford.affordances.models")
    fake.ensure_models = ensure_models
    monkeypatch.setitem(sys.modules, "afford.affordances.models", fake)
    out = tmp_path / "run"
    result = runner.invoke(app, ["evaluate", "--config", str(small), "--out", str(out)])
    _assert_one_line_error(result, "not a model file")
    assert not out.exists()


def test_a_second_evaluate_on_the_same_out_exits_2_naming_the_directory_and_the_pid(tmp_path):
    """Both runs are real processes: a sweep of slow fake episodes, then `afford evaluate`."""
    import os
    import subprocess
    import textwrap
    import time

    config = tmp_path / "hand.yaml"
    config.write_text(SMALL.replace("methods: [hand, learned]", "methods: [hand]"))
    out = tmp_path / "run"
    script = textwrap.dedent(f"""
        import tests.experiments.fakes as fakes
        from afford.experiments.config import load_experiment_config
        from afford.experiments.sweep import run_sweep
        run_sweep(load_experiment_config({str(config)!r}), {str(out)!r}, episode_fn=fakes.slow,
                  workers=1, progress=False)
    """)
    env = os.environ | {
        "PYTHONPATH": os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")]),
        "AFFORD_FAKE_SLEEP": "30",
    }
    first = subprocess.Popen([sys.executable, "-c", script], env=env)
    try:
        deadline = time.monotonic() + 60
        while not (out / "run.json").exists():  # written once the first run holds the lock
            assert first.poll() is None and time.monotonic() < deadline
            time.sleep(0.05)
        second = subprocess.run(
            [sys.executable, "-m", "afford.cli", "evaluate", "--config", str(config), "--out", str(out)],
            env=env, capture_output=True, text=True, timeout=120, cwd=tmp_path,
        )  # fmt: skip
        assert second.returncode == 2, second.stderr
        lines = [line for line in second.stderr.splitlines() if line.strip()]
        assert len(lines) == 1, second.stderr
        assert str(out) in lines[0] and f"pid {first.pid}" in lines[0]
        assert not (out / "episodes.jsonl").exists()  # the second run wrote no episode
    finally:
        first.kill()
        first.wait(timeout=10)


def test_config_by_shipped_name_runs_that_config(tmp_path, fakes, models, monkeypatch):
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "run"
    result = runner.invoke(app, ["evaluate", "--config", "smoke", "--out", str(out), "--task", "1"])
    assert result.exit_code == 0, result.output
    assert json.loads((out / "run.json").read_text())["config"]["name"] == "smoke"


def test_unknown_config_name_exits_2_listing_the_shipped_names(tmp_path, models, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, ["evaluate", "--config", "papr", "--out", str(tmp_path / "r")])
    _assert_one_line_error(result, "no config named 'papr'")
    assert "paper, precise, sensitivity, smoke" in result.output
    assert not (tmp_path / "r").exists()


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--executor", "dask"], "--executor must be local or ray"),
        (["--address", "ray://head:10001"], "--address is for --executor ray only"),
    ],
)
def test_bad_executor_flags_exit_2_with_one_line(tmp_path, small, models, args, needle):
    out = tmp_path / "run"
    result = runner.invoke(app, ["evaluate", "--config", str(small), "--out", str(out), *args])
    _assert_one_line_error(result, needle)
    assert not out.exists()


def test_evaluate_on_ray_writes_the_same_episodes_as_local(tmp_path, small, fakes, models):
    """`--executor ray` starts (and stops) its own local Ray instance."""
    pytest.importorskip("ray") if not os.environ.get("CI") else None
    runs = {}
    for executor in ("local", "ray"):
        out = tmp_path / executor
        result = runner.invoke(app, ["evaluate", "--config", str(small), "--out", str(out),
                                     "--executor", executor])  # fmt: skip
        assert result.exit_code == 0, result.output
        lines = (out / "episodes.jsonl").read_text().splitlines()
        rows = [{k: v for k, v in json.loads(x).items() if not k.endswith("_time_s")} for x in lines]
        runs[executor] = sorted(rows, key=lambda e: (e["task"], e["method"], e["run"]))
        assert (out / "table.md").is_file()
    assert len(runs["ray"]) == 8 and runs["ray"] == runs["local"]


def test_sweep_runs_the_config_per_value_and_writes_the_sensitivity_plot(tmp_path, small, fakes, models):
    out = tmp_path / "noise"
    result = runner.invoke(app, ["evaluate", "--config", str(small), "--out", str(out),
                                 "--sweep", "release_noise=0,0.1"])  # fmt: skip
    assert result.exit_code == 0, result.output
    for value in ("0", "0.1"):
        assert (out / f"release_noise={value}" / "table.md").is_file()
        assert (out / f"release_noise={value}" / "by_type.md").is_file()
    assert (out / "sensitivity.csv").is_file() and (out / "sensitivity.png").is_file()
    assert "release_noise=0.1" in result.output


@pytest.mark.parametrize("sweep_arg,needle", [("colour=1,2", "not a numeric world parameter"),
                                              ("release_noise=0,-1", "release_noise")])
def test_bad_sweep_exits_2_with_one_line_and_writes_nothing(tmp_path, small, models, sweep_arg, needle):
    out = tmp_path / "run"
    result = runner.invoke(app, ["evaluate", "--config", str(small), "--out", str(out), "--sweep", sweep_arg])
    _assert_one_line_error(result, needle)
    assert not out.exists()
