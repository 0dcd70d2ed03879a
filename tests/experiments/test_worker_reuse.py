"""A worker runs many episodes in one process, reusing its configs, models and physics client
(afford.experiments.resources): an episode's result must not depend on what ran before it."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from afford.config import WorldConfig
from afford.experiments import episode, resources
from afford.experiments.types import TIMING_FIELDS, EpisodeResult, EpisodeSpec

MODELS = Path(__file__).resolve().parents[2] / "results" / "paper" / "models"
# Run 0 of the paper config's task 1 cells (their seeds and balanced target types).
LEARNED = EpisodeSpec(task=1, distractors=0, method="learned", run=0, seed=2333092236187763913,
                      models_dir=str(MODELS))
BEFORE = (
    EpisodeSpec(task=3, distractors=0, method="hand", run=0, seed=11),
    EpisodeSpec(task=1, distractors=20, method="careful", run=1, seed=12),
)


def _outcome(result: EpisodeResult) -> dict:
    return {k: v for k, v in result.to_dict().items() if k not in TIMING_FIELDS}


def _alone(spec: EpisodeSpec) -> dict:
    """The episode run alone, in a fresh interpreter (nothing cached, a new physics client)."""
    script = ("import sys; from afford.experiments.episode import run_episode; "
              "from afford.experiments.types import EpisodeSpec; "
              "print(run_episode(EpisodeSpec.from_json(sys.argv[1])).to_json())")
    out = subprocess.run([sys.executable, "-c", script, spec.to_json()], capture_output=True, text=True,
                         check=True, cwd=Path(__file__).parent)
    return _outcome(EpisodeResult.from_json(out.stdout.strip().splitlines()[-1]))


def test_an_episode_after_others_in_one_worker_equals_the_episode_run_alone():
    resources.clear()
    for spec in BEFORE:  # other tasks, scenes and methods first, on the same client and caches
        episode.run_episode(spec)
    after = _outcome(episode.run_episode(LEARNED))
    again = _outcome(episode.run_episode(LEARNED))
    alone = _alone(LEARNED)
    assert after == alone and again == alone
    assert json.dumps(alone)  # a real episode: it planned and acted
    assert alone["plan"], alone["reason"]


def test_edited_models_are_read_again(tmp_path):
    import shutil

    models = tmp_path / "models"
    shutil.copytree(MODELS, models)
    resources.clear()
    first = resources.sampler("learned", world=WorldConfig(), models_dir=models)
    assert resources.sampler("learned", world=WorldConfig(), models_dir=models).models is first.models
    path = models / "cube.pickup.json"
    path.write_text(path.read_text())  # rewritten: a new mtime
    third = resources.sampler("learned", world=WorldConfig(), models_dir=models)
    assert third.models is not first.models and third.models.keys() == first.models.keys()
