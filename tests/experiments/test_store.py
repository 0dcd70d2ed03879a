import json
import os

import pytest

from afford.experiments.store import EpisodeStore, StoreError, atomic_write_text
from afford.experiments.types import EpisodeError, EpisodeResult, EpisodeSpec


def _result(run: int, success: bool = True) -> EpisodeResult:
    spec = EpisodeSpec(task=1, distractors=0, method="hand", run=run, seed=100 + run)
    return EpisodeResult.from_spec(spec, success=success, plan=["move a"], stream_calls={"s": 2},
                                   planning_time_s=0.5)  # fmt: skip


def test_result_round_trips_through_json():
    result = _result(3)
    assert EpisodeResult.from_json(result.to_json()) == result
    failure = EpisodeResult.harness_failure(result.spec, EpisodeError.TIMEOUT, "timeout")
    again = EpisodeResult.from_json(failure.to_json())
    assert again.error is EpisodeError.TIMEOUT and again.planning_time_s is None
    assert EpisodeSpec.from_json(result.spec.to_json()) == result.spec


def test_appended_episodes_load_by_key(tmp_path):
    store = EpisodeStore(tmp_path / "episodes.jsonl")
    assert store.load() == {}
    for run in range(3):
        store.append(_result(run, success=run != 1))
    loaded = store.load()
    assert sorted(loaded) == [(1, 0, "hand", 0), (1, 0, "hand", 1), (1, 0, "hand", 2)]
    assert loaded[(1, 0, "hand", 1)].success is False


def test_half_written_last_line_is_dropped_and_file_repaired(tmp_path):
    store = EpisodeStore(tmp_path / "episodes.jsonl")
    store.append(_result(0))
    store.append(_result(1))
    whole = store.path.read_bytes()
    partial = _result(2).to_json().encode()[:40]
    store.path.write_bytes(whole + partial)
    loaded = store.load()
    assert sorted(k[3] for k in loaded) == [0, 1]
    assert store.dropped_tail
    assert store.path.read_bytes() == whole  # truncated back to the last whole line
    store.append(_result(2))
    assert sorted(k[3] for k in EpisodeStore(store.path).load()) == [0, 1, 2]


def test_garbage_last_line_with_newline_is_dropped(tmp_path):
    store = EpisodeStore(tmp_path / "episodes.jsonl")
    store.append(_result(0))
    with open(store.path, "ab") as f:
        f.write(b'{"task": 1, "distr\n')
    assert list(store.load()) == [(1, 0, "hand", 0)]


def test_corrupt_line_in_the_middle_is_an_error(tmp_path):
    store = EpisodeStore(tmp_path / "episodes.jsonl")
    store.append(_result(0))
    with open(store.path, "ab") as f:
        f.write(b"not json\n")
    store.append(_result(1))
    with pytest.raises(StoreError, match="line 2"):
        store.load()


def test_duplicate_key_keeps_the_first_record(tmp_path):
    store = EpisodeStore(tmp_path / "episodes.jsonl")
    store.append(_result(0, success=True))
    store.append(_result(0, success=False))
    assert store.load()[(1, 0, "hand", 0)].success is True


def test_atomic_write_leaves_no_temp_files(tmp_path):
    target = tmp_path / "table.csv"
    atomic_write_text(target, "a\n")
    atomic_write_text(target, "b\n")
    assert target.read_text() == "b\n"
    assert os.listdir(tmp_path) == ["table.csv"]


def test_numpy_values_are_written_as_plain_json():
    import numpy as np

    spec = EpisodeSpec(task=1, distractors=0, method="hand", run=0, seed=1)
    result = EpisodeResult.from_spec(spec, success=np.bool_(True), planning_time_s=np.float64(0.25),
                                     search_calls=np.int64(2), execution_time_s=float("nan"))  # fmt: skip
    data = json.loads(result.to_json())
    assert data["success"] is True and data["planning_time_s"] == 0.25
    assert data["execution_time_s"] is None
