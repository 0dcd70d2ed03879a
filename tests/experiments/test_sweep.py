import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from afford.experiments.config import ExperimentConfig
from afford.experiments.store import EpisodeStore
from afford.experiments.sweep import RunDirError, check_run_dir, run_sweep
from afford.experiments.types import TIMING_FIELDS, EpisodeError

from . import fakes

TABLES = ("table.csv", "table.md", "failures.csv")


def _config(**kw) -> ExperimentConfig:
    base = {"name": "t", "tasks": [1, 2], "distractors": [0, 20], "runs": 3,
            "max_planning_time": 1.0, "episode_timeout": 20.0, "workers": 2}  # fmt: skip
    return ExperimentConfig(**(base | kw))


def _episodes(out: Path) -> list[dict]:
    lines = (out / "episodes.jsonl").read_text().splitlines()
    records = [json.loads(line) for line in lines]
    for record in records:
        for name in TIMING_FIELDS:
            record.pop(name)
    return sorted(records, key=lambda r: (r["task"], r["distractors"], r["method"], r["run"]))


def test_worker_count_does_not_change_episodes_or_tables(tmp_path):
    config = _config()
    one = run_sweep(config, tmp_path / "one", episode_fn=fakes.seeded, workers=1, progress=False)
    two = run_sweep(config, tmp_path / "two", episode_fn=fakes.seeded, workers=2, progress=False)
    assert one.planned == two.planned == 2 * 2 * 2 * 3
    assert _episodes(tmp_path / "one") == _episodes(tmp_path / "two")
    assert len(_episodes(tmp_path / "one")) == one.planned
    for name in (*TABLES, "timing.csv"):
        assert (tmp_path / "one" / name).read_text() == (tmp_path / "two" / name).read_text()


def test_run_dir_holds_every_output_and_the_run_record(tmp_path):
    summary = run_sweep(_config(), tmp_path / "run", episode_fn=fakes.seeded, progress=False,
                        models_dir=tmp_path / "models")  # fmt: skip
    names = {p.name for p in (tmp_path / "run").iterdir()}
    assert {*TABLES, "timing.csv", "success.png", "planning_time.png", "episodes.jsonl",
            "config.yaml", "run.json"} <= names  # fmt: skip
    assert not [n for n in names if n.endswith(".tmp")]
    record = json.loads(summary.files["run_json"].read_text())
    assert record["config"]["seed"] == 0 and record["config"]["runs"] == 3
    assert set(record["versions"]) >= {"afford", "numpy", "scipy", "pybullet", "pandas"}
    assert record["git_commit"] == "unknown" or len(record["git_commit"]) == 40
    assert record["models_dir"] == str(tmp_path / "models")
    assert all(e["models_dir"] == str(tmp_path / "models") for e in _episodes(tmp_path / "run"))
    assert summary.table_md.startswith("# t:")


def test_rerun_skips_recorded_episodes_and_more_runs_extend(tmp_path):
    out = tmp_path / "run"
    first = run_sweep(_config(runs=2), out, episode_fn=fakes.seeded, progress=False)
    again = run_sweep(_config(runs=2), out, episode_fn=fakes.seeded, progress=False)
    assert (first.ran, again.ran, again.skipped) == (16, 0, 16)
    more = run_sweep(_config(runs=3), out, episode_fn=fakes.seeded, progress=False)
    assert (more.ran, more.skipped) == (8, 16)
    assert len(_episodes(out)) == 24
    run_sweep(_config(runs=3), tmp_path / "fresh", episode_fn=fakes.seeded, progress=False)
    for name in TABLES:
        assert (out / name).read_text() == (tmp_path / "fresh" / name).read_text()


def test_fewer_tasks_filter_the_tables_without_losing_episodes(tmp_path):
    out = tmp_path / "run"
    run_sweep(_config(), out, episode_fn=fakes.seeded, progress=False)
    only = run_sweep(_config(tasks=[2]), out, episode_fn=fakes.seeded, progress=False)
    assert (only.planned, only.ran) == (12, 0)
    assert "| Task 2 |" in only.table_md and "Task 1" not in only.table_md
    assert len(_episodes(out)) == 24


@pytest.mark.parametrize("change", [{"seed": 7}, {"max_planning_time": 2.0}])
def test_resume_refuses_a_run_dir_recorded_with_other_episodes(tmp_path, change):
    out = tmp_path / "run"
    run_sweep(_config(runs=1), out, episode_fn=fakes.seeded, progress=False)
    before = (out / "episodes.jsonl").read_bytes()
    with pytest.raises(RunDirError, match=next(iter(change))):
        run_sweep(_config(runs=1, **change), out, episode_fn=fakes.seeded, progress=False)
    assert (out / "episodes.jsonl").read_bytes() == before


def test_out_dir_that_is_a_file_is_refused(tmp_path):
    target = tmp_path / "taken"
    target.write_text("x")
    with pytest.raises(RunDirError, match="not a directory"):
        check_run_dir(_config(), target)


def test_faults_are_recorded_per_episode_and_the_sweep_goes_on(tmp_path):
    config = _config(tasks=[1], distractors=[0], runs=5, episode_timeout=2.0)
    summary = run_sweep(config, tmp_path / "run", episode_fn=fakes.faulty, progress=False)
    episodes = {(e["method"], e["run"]): e for e in _episodes(tmp_path / "run")}
    assert len(episodes) == 10 and summary.harness_failures == 3
    assert episodes[("hand", 1)]["error"] == EpisodeError.EXCEPTION
    assert "sampler exploded" in episodes[("hand", 1)]["reason"]
    assert episodes[("hand", 2)]["error"] == EpisodeError.TIMEOUT
    assert episodes[("hand", 3)]["error"] == EpisodeError.CRASH
    failures = (tmp_path / "run" / "failures.csv").read_text()
    assert "sampler exploded" in failures and "timeout" in failures and "crash" in failures


def test_half_written_last_line_is_redone(tmp_path):
    out = tmp_path / "run"
    run_sweep(_config(runs=2), out, episode_fn=fakes.seeded, progress=False)
    reference = {name: (out / name).read_text() for name in TABLES}
    path = out / "episodes.jsonl"
    lines = path.read_bytes().splitlines(keepends=True)
    path.write_bytes(b"".join(lines[:-1]) + lines[-1][:25])  # killed mid-write
    summary = run_sweep(_config(runs=2), out, episode_fn=fakes.seeded, progress=False)
    assert summary.ran == 1
    assert len(path.read_bytes().splitlines()) == len(lines)
    assert {name: (out / name).read_text() for name in TABLES} == reference


def _import_root() -> str:
    """The sys.path entry from which `fakes` is importable under its module name."""
    depth = len(fakes.__name__.split("."))
    return str(Path(fakes.__file__).resolve().parents[depth - 1])


def test_sweep_killed_with_sigkill_resumes_to_the_uninterrupted_table(tmp_path):
    config = _config(tasks=[1, 2, 3], runs=4)  # 48 episodes of >= 0.1 s on 2 workers
    killed, reference = tmp_path / "killed", tmp_path / "reference"
    script = textwrap.dedent(f"""
        import {fakes.__name__} as fakes
        from afford.experiments.config import ExperimentConfig
        from afford.experiments.sweep import run_sweep
        config = ExperimentConfig.model_validate_json({config.model_dump_json()!r})
        run_sweep(config, {str(killed)!r}, episode_fn=fakes.slow, workers=2, progress=False)
    """)
    env = os.environ | {
        "PYTHONPATH": os.pathsep.join([_import_root(), os.environ.get("PYTHONPATH", "")]),
        "AFFORD_FAKE_SLEEP": "0.1",
    }
    process = subprocess.Popen([sys.executable, "-c", script], env=env)
    episodes = killed / "episodes.jsonl"
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:
        if episodes.exists() and len(episodes.read_bytes().splitlines()) >= 12:
            break
        assert process.poll() is None, "the sweep ended before it could be killed"
        time.sleep(0.02)
    process.send_signal(signal.SIGKILL)
    process.wait(timeout=10)
    done_before = len(EpisodeStore(episodes).load())
    assert 12 <= done_before < 48
    assert not (killed / "table.csv").exists()

    resumed = run_sweep(config, killed, episode_fn=fakes.seeded, progress=False)
    assert resumed.skipped >= done_before and resumed.ran == 48 - resumed.skipped
    run_sweep(config, reference, episode_fn=fakes.seeded, progress=False)
    assert _episodes(killed) == _episodes(reference)  # none lost, none duplicated
    for name in TABLES:
        assert (killed / name).read_text() == (reference / name).read_text()
