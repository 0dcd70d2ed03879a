"""The experiment config: which cells (tasks x distractors x methods) and how many runs of each.

Loaded from `afford/configs/experiments/*.yaml` through :func:`afford.config.load_model`, so a typo, a
wrong type or a non-positive count fails at load time with a one-line :class:`ConfigError`.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

from pydantic import ConfigDict, Field, ValidationInfo, field_validator

from afford.config import CONFIG_DIR, ConfigError, Strict, load_model, validate
from afford.experiments.budget import DEFAULT_MAX_SEARCH_CALLS, DEFAULT_MAX_STREAM_CALLS
from afford.tasks import TASKS, choices_text, task_ids

EXPERIMENTS_DIR = CONFIG_DIR / "experiments"
DEFAULT_CONFIG = EXPERIMENTS_DIR / "paper.yaml"

Method = Literal["hand", "careful", "learned", "learned-generic"]

EPISODE_FIELDS = ("seed", "max_planning_time", "replan", "world", "max_search_calls", "max_stream_calls")
"""Config fields that change what an episode does: a run directory recorded with other values
cannot be resumed. (`runs`, `tasks`, ... only extend or filter the set of episodes.)"""


class ExperimentConfig(Strict):
    """One sweep. Strict types: `runs: "10"` or `runs: true` is an error, not a coercion."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)

    name: str = Field(min_length=1, pattern=r"^[A-Za-z0-9_.-]+$")
    tasks: list[int] = Field(default_factory=lambda: list(task_ids()), min_length=1)
    distractors: list[int] = Field(default=[0, 20], min_length=1)
    methods: list[Method] = Field(default=["hand", "learned"], min_length=1)
    runs: int = Field(default=10, gt=0)
    seed: int = Field(default=0, ge=0)
    max_planning_time: float = Field(default=30.0, gt=0)  # seconds: a safety limit, not the budget
    # the planning budget per episode, in planner work (afford.experiments.budget)
    max_search_calls: int = Field(default=DEFAULT_MAX_SEARCH_CALLS, gt=0)
    max_stream_calls: int = Field(default=DEFAULT_MAX_STREAM_CALLS, gt=0)
    replan: int = Field(default=0, ge=0)  # replans allowed after a failed or missed step
    episode_timeout: float = Field(default=120.0, gt=0)  # seconds, hard limit per episode
    workers: int = Field(default=2, gt=0)
    # world parameters overridden in every episode (afford.config.WorldConfig fields), e.g.
    # {release_noise: 0.1}; a sensitivity sweep sets one per sub-directory
    world: dict[str, float] = Field(default_factory=dict)

    @field_validator("world")
    @classmethod
    def _world_fields(cls, values: dict[str, float]) -> dict[str, float]:
        from afford.config import WorldConfig

        unknown = sorted(set(values) - set(WorldConfig.model_fields))
        if unknown:
            raise ValueError(f"unknown world parameter(s) {unknown} (known: {', '.join(WorldConfig.model_fields)})")
        WorldConfig(**values)  # each value must be one the world accepts
        return values

    @field_validator("tasks", "distractors", "methods")
    @classmethod
    def _unique(cls, values: list) -> list:
        if len(set(values)) != len(values):
            raise ValueError("values must be distinct")
        return values

    @field_validator("tasks")
    @classmethod
    def _known_tasks(cls, values: list[int]) -> list[int]:
        unknown = [v for v in values if v not in TASKS]
        if unknown:
            raise ValueError(f"unknown task(s) {unknown} (known: {choices_text()})")
        return values

    @field_validator("distractors")
    @classmethod
    def _non_negative(cls, values: list[int]) -> list[int]:
        if any(v < 0 for v in values):
            raise ValueError("distractor counts must be >= 0")
        return values

    @field_validator("episode_timeout")
    @classmethod
    def _timeout_covers_planning(cls, value: float, info: ValidationInfo) -> float:
        planning = info.data.get("max_planning_time")
        if planning is not None and value <= planning:
            raise ValueError(f"must exceed max_planning_time ({planning:g} s), got {value:g} s")
        return value

    def with_overrides(self, source: str = "command line", **overrides: Any) -> ExperimentConfig:
        """A validated copy with the given fields replaced (None means "keep")."""
        updates = {k: v for k, v in overrides.items() if v is not None}
        if not updates:
            return self
        return validate(ExperimentConfig, {**self.model_dump(), **updates}, source)

    def episode_fields(self) -> dict[str, Any]:
        return {name: getattr(self, name) for name in EPISODE_FIELDS}


def load_experiment_config(path: Path | str | None = None) -> ExperimentConfig:
    """Load and validate an experiment config (default: the paper's setting)."""
    return load_model(ExperimentConfig, path if path is not None else DEFAULT_CONFIG)


__all__ = [
    "DEFAULT_CONFIG",
    "EPISODE_FIELDS",
    "EXPERIMENTS_DIR",
    "ConfigError",
    "ExperimentConfig",
    "load_experiment_config",
]
