"""Experiments: episodes, sweeps over cells x runs, parallel executors, result tables and plots.

The value types are imported eagerly (they are light); the sweep machinery (pandas, matplotlib,
multiprocessing) is imported on first use, so `from afford.experiments.types import ...` in a
worker or in the episode module stays cheap.
"""

from __future__ import annotations

import importlib
from typing import Any

from afford.experiments.types import EpisodeError, EpisodeKey, EpisodeResult, EpisodeSpec

_LAZY = {
    "ExperimentConfig": "afford.experiments.config",
    "load_experiment_config": "afford.experiments.config",
    "run_sweep": "afford.experiments.sweep",
    "plan_episodes": "afford.experiments.sweep",
    "SweepSummary": "afford.experiments.sweep",
    "episode_seed": "afford.experiments.seeds",
    "wilson_interval": "afford.experiments.stats",
    "mcnemar_exact": "afford.experiments.stats",
}

__all__ = ["EpisodeError", "EpisodeKey", "EpisodeResult", "EpisodeSpec", *_LAZY]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'afford.experiments' has no attribute {name!r}")
