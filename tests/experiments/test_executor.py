from dataclasses import replace

import pytest

from afford.experiments.executor import LocalExecutor
from afford.experiments.types import EpisodeError, EpisodeSpec

from . import fakes


def _specs(runs: int) -> list[EpisodeSpec]:
    return [
        EpisodeSpec(task=1, distractors=0, method=m, run=r, seed=1000 + r, max_planning_time=1.0)
        for r in range(runs)
        for m in ("hand", "learned")
    ]


def test_exception_hang_and_crash_are_recorded_and_the_rest_run(tmp_path):
    specs = _specs(6)
    log = tmp_path / "workers.log"
    with LocalExecutor(fakes.faulty, workers=2, timeout=1.0, log_path=log) as executor:
        results = {r.key: r for r in executor.run(specs)}
    assert sorted(results) == sorted(s.key for s in specs)

    raised = results[(1, 0, "hand", 1)]
    assert (raised.success, raised.error) == (False, EpisodeError.EXCEPTION)
    assert "RuntimeError: sampler exploded on seed 1001" in raised.reason

    hung = results[(1, 0, "hand", 2)]
    assert (hung.success, hung.error) == (False, EpisodeError.TIMEOUT)
    assert "timeout" in hung.reason and hung.wall_time_s >= 1.0

    died = results[(1, 0, "hand", 3)]
    assert (died.success, died.error) == (False, EpisodeError.CRASH)
    assert "exit code 3" in died.reason

    for key, result in results.items():
        if key[2] == "learned" or key[3] in (0, 4, 5):
            assert result.error is EpisodeError.NONE
            assert replace(result, wall_time_s=None) == fakes.seeded(result.spec)
    assert "Traceback" in log.read_text()  # the exception's traceback went to the worker log


def test_results_do_not_depend_on_the_worker_count():
    specs = _specs(5)
    outcomes = []
    for workers in (1, 3):
        with LocalExecutor(fakes.seeded, workers=workers, timeout=30) as executor:
            results = sorted(executor.run(specs), key=lambda r: r.key)
        outcomes.append([r.to_dict() | {"wall_time_s": None} for r in results])
    assert outcomes[0] == outcomes[1]


def test_a_result_of_the_wrong_type_is_the_episodes_failure():
    with LocalExecutor(fakes.wrong_type, workers=1, timeout=30) as executor:
        [result] = list(executor.run(_specs(1)[:1]))
    assert result.error is EpisodeError.EXCEPTION
    assert "not EpisodeResult" in result.reason


def test_episode_function_must_reach_workers_by_import():
    with pytest.raises(TypeError, match="picklable"):
        LocalExecutor(lambda spec: None, workers=1, timeout=1)


def test_worker_count_and_timeout_must_be_positive():
    with pytest.raises(ValueError):
        LocalExecutor(fakes.seeded, workers=0, timeout=1)
    with pytest.raises(ValueError):
        LocalExecutor(fakes.seeded, workers=1, timeout=0)
