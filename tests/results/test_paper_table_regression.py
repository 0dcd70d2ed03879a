"""CI regression of the committed results (results/paper/, made by the command in results/README.md).

The full paper sweep (120 episodes) does not fit CI's budget, so CI reruns a declared subset:
the first REGRESSION_RUNS runs of every cell. Episodes are seeded by (task, distractors, run), so
these are the very episodes recorded in the baseline, and the world, the samplers and the planner
are deterministic; the only source of difference is a planning budget running out on a loaded
machine. The tolerance says how much of that we accept.
"""

from __future__ import annotations

import json
import os
from collections import Counter
from pathlib import Path

import pytest

from afford.affordances.models import learn_models
from afford.config import CONFIG_DIR, REPO_ROOT, load_catalogue
from afford.experiments.config import load_experiment_config
from afford.experiments.sweep import run_sweep

BASELINE = REPO_ROOT / "results" / "paper"
REGRESSION_RUNS = int(os.environ.get("AFFORD_REGRESSION_RUNS", "2"))
MAX_CELL_MOVE = 1  # successes a cell may gain or lose over its REGRESSION_RUNS episodes
MAX_FLIPPED = 3  # episodes (of all in the subset) whose outcome may differ from the baseline


def _episodes(path: Path) -> dict[tuple, dict]:
    out = {}
    for line in path.read_text().splitlines():
        row = json.loads(line)
        out[(row["task"], row["distractors"], row["method"], row["run"])] = row
    return out


def _successes(episodes: dict[tuple, dict]) -> Counter:
    return Counter({key[:3]: 0 for key in episodes}) + Counter(
        key[:3] for key, row in episodes.items() if row["success"]
    )


@pytest.mark.slow
def test_rerun_of_the_paper_subset_matches_the_committed_table(tmp_path):
    baseline_all = _episodes(BASELINE / "episodes.jsonl")
    config = load_experiment_config(CONFIG_DIR / "experiments" / "paper.yaml").with_overrides(
        runs=REGRESSION_RUNS, tasks=sorted({key[0] for key in baseline_all}),  # the tasks recorded
    )
    models = tmp_path / "models"
    learn_models(load_catalogue(), models)  # what `afford learn` does by default (seed 0)
    run_sweep(config, tmp_path / "run", models_dir=models, progress=False)
    rerun = _episodes(tmp_path / "run" / "episodes.jsonl")
    baseline = {k: v for k, v in baseline_all.items() if k[3] < REGRESSION_RUNS}
    assert set(rerun) == set(baseline), "the subset must be episodes the baseline recorded"
    assert all(rerun[k]["seed"] == baseline[k]["seed"] for k in rerun), "scene seeds changed"

    flipped = sorted(k for k in rerun if rerun[k]["success"] != baseline[k]["success"])
    moved = {cell: n - _successes(baseline)[cell] for cell, n in _successes(rerun).items()}
    report = "\n".join(
        f"  {k}: baseline {baseline[k]['success']} ({baseline[k]['reason']}), "
        f"now {rerun[k]['success']} ({rerun[k]['reason']})" for k in flipped
    )
    assert all(abs(d) <= MAX_CELL_MOVE for d in moved.values()), f"cells moved: {moved}\n{report}"
    assert len(flipped) <= MAX_FLIPPED, f"{len(flipped)} episodes changed outcome:\n{report}"
