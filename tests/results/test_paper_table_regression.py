"""CI regression of the committed reference results (results/paper/, made by results/README.md).

Three checks, each able to fail:

1. **Replay.** A fixed sample of the committed episodes (one run of every cell and method, chosen
   by a hash of the cell, so runs and target types vary) is run again from scratch, with the
   reference models shipped in results/paper/models (a test relearns one type and checks that
   `afford learn`'s defaults give the same bytes). The planning budget is counted in planner work,
   not seconds, and the world, the samplers and the planner are seeded, so each episode must give
   exactly its recorded success, failed step, failed action and plan length. A sampler that
   removes (or invents) an effect changes these and fails here.
2. **The tables are what the episodes give.** The committed tables are recomputed from the
   committed episodes.jsonl; nothing in them may be edited by hand.
3. **The claims hold.** `results/paper/claims.yaml` lists every comparison the README states
   (which method beats which, in which cell, and whether significantly). Each is recomputed from
   the committed episodes; a gap that changes sign or loses significance fails.
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import pytest
import yaml

from afford.config import REPO_ROOT
from afford.experiments.config import load_experiment_config
from afford.experiments.types import EpisodeResult, EpisodeSpec

BASELINE = REPO_ROOT / "results" / "paper"
SAMPLE_PER_CELL = int(os.environ.get("AFFORD_REGRESSION_PER_CELL", "1"))
SIGNIFICANCE = 0.05
COMPARED = ("success", "failed_step", "failed_action")


def committed_results() -> list[EpisodeResult]:
    lines = (BASELINE / "episodes.jsonl").read_text().splitlines()
    return [EpisodeResult.from_json(line) for line in lines if line.strip()]


def committed_config():
    return load_experiment_config(BASELINE / "config.yaml")


def sample_runs(task: int, distractors: int, method: str, runs: int, k: int) -> list[int]:
    """k distinct runs of a cell, chosen by a stable hash of the cell (not always run 0)."""
    digest = hashlib.sha256(f"{task}/{distractors}/{method}".encode()).digest()
    start = int.from_bytes(digest[:8], "big") % runs
    return [(start + i * max(1, runs // k)) % runs for i in range(min(k, runs))]


def regression_sample(results: list[EpisodeResult], runs: int) -> list[EpisodeResult]:
    by_key = {r.key: r for r in results}
    cells = sorted({(r.task, r.distractors, r.method) for r in results})
    picked = []
    for task, distractors, method in cells:
        for run in sample_runs(task, distractors, method, runs, SAMPLE_PER_CELL):
            picked.append(by_key[(task, distractors, method, run)])
    return picked


def test_regression_sample_covers_every_cell_and_method():
    results = committed_results()
    config = committed_config()
    sample = regression_sample(results, config.runs)
    cells = {(r.task, r.distractors, r.method) for r in results}
    assert {(r.task, r.distractors, r.method) for r in sample} == cells
    assert len({r.run for r in sample}) > 1, "the sample must not be run 0 everywhere"


REFERENCE_MODELS = BASELINE / "models"  # what `afford learn` made for the reference run (shipped)


def test_shipped_reference_models_are_what_afford_learn_makes(tmp_path):
    """The committed models are `afford learn`'s defaults: relearning one type gives the same bytes."""
    from afford.affordances.models import learn_models
    from afford.config import load_catalogue

    learn_models(load_catalogue(), tmp_path, types=["cube"])
    made = sorted(p.name for p in tmp_path.iterdir() if p.name.startswith("cube."))
    assert made, "learning cube made no model files"
    for name in made:
        assert (tmp_path / name).read_bytes() == (REFERENCE_MODELS / name).read_bytes(), name


def _plan_length(result: EpisodeResult) -> int:
    return len(result.plan or ())


@pytest.mark.slow
def test_sampled_episodes_replay_exactly(tmp_path):
    from afford.experiments.executor import make_executor
    from afford.experiments.sweep import default_episode_fn

    config = committed_config()
    sample = regression_sample(committed_results(), config.runs)
    specs = [EpisodeSpec.from_dict({**r.spec.to_dict(), "models_dir": str(REFERENCE_MODELS)})
             for r in sample]  # fmt: skip
    with make_executor("local", default_episode_fn(), workers=2, timeout=config.episode_timeout,
                       log_path=tmp_path / "workers.log") as pool:  # fmt: skip
        replayed = {r.key: r for r in pool.run(specs)}
    differences = []
    for recorded in sample:
        now = replayed[recorded.key]
        was = {f: getattr(recorded, f) for f in COMPARED} | {"plan_length": _plan_length(recorded)}
        got = {f: getattr(now, f) for f in COMPARED} | {"plan_length": _plan_length(now)}
        if was != got:
            differences.append(f"  {recorded.key}: recorded {was} ({recorded.reason}); "
                               f"now {got} ({now.reason})")  # fmt: skip
    assert not differences, f"{len(differences)} of {len(sample)} episodes differ:\n" + "\n".join(
        differences
    )


def test_committed_tables_are_what_the_committed_episodes_give(tmp_path):
    from afford.experiments.tables import write_tables

    config = committed_config()
    title = f"{config.name}: success rate by task, extra objects and method"  # as run_sweep writes it
    write_tables(committed_results(), tmp_path, title=title, tasks=config.tasks,
                 methods=config.methods)  # fmt: skip
    for name in ("table.csv", "table.md", "failures.csv"):
        committed = BASELINE / name
        if committed.exists():
            assert (tmp_path / name).read_text() == committed.read_text(), f"{name} was not made from episodes.jsonl"


def _claims() -> list[dict]:
    path = BASELINE / "claims.yaml"
    if not path.exists():
        pytest.skip("results/paper/claims.yaml lists no claims")
    return yaml.safe_load(path.read_text())["claims"]


def test_every_claimed_gap_keeps_its_sign_and_significance():
    from afford.experiments.tables import paired_comparisons, results_frame

    frame = results_frame(committed_results())
    table = paired_comparisons(frame, committed_config().methods)
    broken = []
    for claim in _claims():
        better, worse = claim["better"], claim["worse"]
        rows = table[(table.task == claim["task"]) & (table.distractors == claim["distractors"])
                     & table.method_a.isin([better, worse]) & table.method_b.isin([better, worse])]  # fmt: skip
        assert len(rows) == 1, f"no paired comparison for claim {claim}"
        row = rows.iloc[0]
        rate = {row.method_a: row.a_rate, row.method_b: row.b_rate}
        if not rate[better] > rate[worse]:
            broken.append(f"{claim}: {better} {rate[better]:.2f} is not above {worse} {rate[worse]:.2f}")
        elif claim.get("significant", False) and not row.p_value < SIGNIFICANCE:
            broken.append(f"{claim}: p = {row.p_value:.3g} is not below {SIGNIFICANCE}")
    assert not broken, "claims in results/paper/claims.yaml no longer hold:\n" + "\n".join(broken)


def test_claims_name_methods_and_cells_of_the_committed_run():
    config = committed_config()
    for claim in _claims():
        assert claim["task"] in config.tasks and claim["distractors"] in config.distractors, claim
        assert {claim["better"], claim["worse"]} <= set(config.methods), claim
    json.dumps(_claims())  # plain data only
    assert Path(BASELINE / "claims.yaml").read_text().strip()
