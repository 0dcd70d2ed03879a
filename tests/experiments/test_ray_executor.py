"""The Ray executor against a local `ray.init(num_cpus=2)` instance (started once per module).

Ray is an extra (`pip install 'afford[ray]'`); without it these tests skip, except under CI
(CI=true), where .ci/run installs it and a missing Ray is a failure.
"""

import importlib
import json
import os
import sys
from dataclasses import replace
from pathlib import Path

import pytest

from afford.experiments.config import ExperimentConfig
from afford.experiments.executor import ExecutorKind, LocalExecutor, make_executor
from afford.experiments.sweep import run_sweep
from afford.experiments.types import EpisodeError, EpisodeSpec

from . import fakes

ray = importlib.import_module("ray") if os.environ.get("CI") else pytest.importorskip("ray")

TIMINGS = ("planning_time_s", "execution_time_s", "scene_time_s", "wall_time_s")


@pytest.fixture(scope="module", autouse=True)
def ray_cluster():
    """A local Ray instance with 2 CPUs; its workers import from this test's sys.path."""
    if ray.is_initialized():
        ray.shutdown()
    before = os.environ.get("PYTHONPATH")
    os.environ["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)  # inherited by workers
    try:
        ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    finally:
        if before is None:
            del os.environ["PYTHONPATH"]
        else:
            os.environ["PYTHONPATH"] = before
    yield
    ray.shutdown()


def _specs(runs: int) -> list[EpisodeSpec]:
    return [
        EpisodeSpec(task=1, distractors=0, method=m, run=r, seed=1000 + r, max_planning_time=1.0)
        for r in range(runs)
        for m in ("hand", "learned")
    ]


def _without_timings(result) -> dict:
    return {k: v for k, v in result.to_dict().items() if k not in TIMINGS}


def test_exception_hang_and_crash_are_recorded_and_the_rest_run(tmp_path):
    specs = _specs(6)
    log = tmp_path / "workers.log"
    with make_executor("ray", fakes.faulty, workers=2, timeout=2.0, log_path=log) as executor:
        results = {r.key: r for r in executor.run(specs)}
    assert sorted(results) == sorted(s.key for s in specs)

    raised = results[(1, 0, "hand", 1)]
    assert (raised.success, raised.error) == (False, EpisodeError.EXCEPTION)
    assert "RuntimeError: sampler exploded on seed 1001" in raised.reason

    hung = results[(1, 0, "hand", 2)]
    assert (hung.success, hung.error) == (False, EpisodeError.TIMEOUT)
    assert "timeout" in hung.reason and hung.wall_time_s >= 2.0

    died = results[(1, 0, "hand", 3)]
    assert (died.success, died.error) == (False, EpisodeError.CRASH)
    assert "died" in died.reason

    for key, result in results.items():
        if key[2] == "learned" or key[3] in (0, 4, 5):
            assert result.error is EpisodeError.NONE
            assert replace(result, wall_time_s=None) == fakes.seeded(result.spec)
    assert "Traceback" in log.read_text()  # the exception's traceback reached the driver's log


def test_real_episodes_are_identical_to_the_local_executors(tmp_path):
    specs = [
        EpisodeSpec(task=task, distractors=0, method="hand", run=run, seed=100 + run,
                    max_planning_time=30.0)  # fmt: skip
        for task in (1, 3)
        for run in range(3)
    ]
    from afford.experiments.episode import run_episode

    outcomes = {}
    for kind in ExecutorKind:
        with make_executor(kind, run_episode, workers=2, timeout=120) as executor:
            results = sorted(executor.run(specs), key=lambda r: r.key)
        assert [r.error for r in results] == [EpisodeError.NONE] * len(specs)
        outcomes[kind] = [_without_timings(r) for r in results]
    assert outcomes[ExecutorKind.RAY] == outcomes[ExecutorKind.LOCAL]
    assert {r["success"] for r in outcomes[ExecutorKind.LOCAL]} == {True, False}  # not trivial


def _episodes(out: Path) -> list[dict]:
    lines = (out / "episodes.jsonl").read_text().splitlines()
    rows = [{k: v for k, v in json.loads(x).items() if k not in TIMINGS} for x in lines]
    return sorted(rows, key=lambda e: (e["task"], e["distractors"], e["method"], e["run"]))


def test_a_ray_sweep_writes_the_local_sweeps_episodes_and_tables_and_resumes(tmp_path):
    config = ExperimentConfig(name="t", tasks=[1, 2], distractors=[0, 20], runs=3, workers=2)
    local = run_sweep(config, tmp_path / "local", episode_fn=fakes.seeded, progress=False)
    short = config.with_overrides(runs=1)
    first = run_sweep(short, tmp_path / "ray", episode_fn=fakes.seeded, progress=False,
                      executor="ray")  # fmt: skip
    assert first.ran == 2 * 2 * 2
    resumed = run_sweep(config, tmp_path / "ray", episode_fn=fakes.seeded, progress=False,
                        executor="ray")  # fmt: skip
    assert (resumed.skipped, resumed.ran) == (first.ran, local.ran - first.ran)
    assert _episodes(tmp_path / "ray") == _episodes(tmp_path / "local")
    for name in ("table.csv", "table.md", "failures.csv"):
        assert (tmp_path / "ray" / name).read_text() == (tmp_path / "local" / name).read_text()


def test_results_do_not_depend_on_the_executor_or_the_worker_count():
    specs = _specs(4)
    outcomes = []
    with LocalExecutor(fakes.seeded, workers=2, timeout=30) as executor:
        outcomes.append([_without_timings(r) for r in sorted(executor.run(specs), key=lambda r: r.key)])
    for workers in (1, 2):
        with make_executor("ray", fakes.seeded, workers=workers, timeout=30) as executor:
            outcomes.append([_without_timings(r) for r in sorted(executor.run(specs), key=lambda r: r.key)])
    assert outcomes[0] == outcomes[1] == outcomes[2]
