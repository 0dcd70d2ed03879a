"""Task configs (afford/configs/tasks/*.yaml) and the task instance a scene generator makes of one."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from pydantic import Field, StrictInt, field_validator, model_validator

from afford.config import CONFIG_DIR, Catalogue, ConfigError, Strict, WorldConfig, load_model
from afford.geometry.placement import Region
from afford.geometry.poses import Pose
from afford.scene import SceneSpec


class TaskConfig(Strict):
    """One task family. Lists of type names refer to the catalogue."""

    task: StrictInt  # a number in afford.tasks.TASKS
    name: str
    distractors: int = Field(default=0, ge=0, le=200)
    targets: list[str] = Field(min_length=1)
    distractor_types: list[str] = Field(min_length=1)
    furniture: list[str] = Field(default_factory=lambda: ["sofa", "table", "armchair"])
    furniture_count: int = Field(default=2, ge=0, le=6)
    blockers: list[str] = Field(default_factory=lambda: ["crate"], min_length=1)
    supports: list[str] = Field(default_factory=lambda: ["crate"], min_length=1)
    region_size: tuple[float, float] = (0.5, 0.5)
    cabinets: list[str] = Field(default_factory=lambda: ["cabinet"], min_length=1)  # tasks 4, 5
    cabinet_count: tuple[int, int] = (1, 1)  # tasks 4, 5: drawn uniformly in [min, max]
    tolerance_xy: float = Field(default=0.05, gt=0)
    tolerance_z: float = Field(default=0.03, gt=0)
    algorithm: Literal["focused", "incremental"] = "focused"
    max_planning_time: float = Field(default=60.0, gt=0)
    world: WorldConfig = WorldConfig()

    @field_validator("task")
    @classmethod
    def _known_task(cls, value: int) -> int:
        from afford.tasks.registry import TASKS, choices_text  # the registry imports this module

        if value not in TASKS:
            raise ValueError(f"unknown task {value} (known: {choices_text()})")
        return value

    @model_validator(mode="after")
    def _check(self) -> TaskConfig:
        if min(self.region_size) <= 0:
            raise ValueError("region_size must be positive")
        if not 1 <= self.cabinet_count[0] <= self.cabinet_count[1] <= 6:
            raise ValueError("cabinet_count must be [min, max] with 1 <= min <= max <= 6")
        return self

    def check_types(self, catalogue: Catalogue, source: str) -> None:
        """Every type name must be in the catalogue; raise a one-line ConfigError otherwise."""
        fields = {
            "targets": (self.targets, catalogue.objects),
            "distractor_types": (self.distractor_types, catalogue.objects),
            "blockers": (self.blockers, catalogue.objects),
            "supports": (self.supports, catalogue.objects),
            "furniture": (self.furniture, catalogue.furniture),
            "cabinets": (self.cabinets, catalogue.cabinets),
        }
        for field, (names, known) in fields.items():
            for name in names:
                if name not in known:
                    raise ConfigError(
                        f"{source}: {field}: unknown type {name!r} (known: {', '.join(sorted(known))})"
                    )


def task_config_path(task: int) -> Path:
    return CONFIG_DIR / "tasks" / f"task{task}.yaml"


def load_task(path: Path | str, catalogue: Catalogue) -> TaskConfig:
    config = load_model(TaskConfig, path)
    config.check_types(catalogue, str(path))
    return config


@dataclass(frozen=True)
class TaskInstance:
    """A generated episode's scene and goal. Goal data is what the planner is told (it is part of
    the task statement, not hidden state)."""

    config: TaskConfig
    seed: int
    scene: SceneSpec
    target: str
    goal_region: Region | None = None  # task 1: where the target must come to rest
    interior: Region | None = None  # task 2: the floor inside the enclosure
    blocker: str | None = None  # task 2
    support: str | None = None  # task 3
    goal_pose: Pose | None = None  # task 3: the mid-air pose
    cabinets: tuple[str, ...] = ()  # tasks 4, 5: the cabinets' names (task 4: the target is in the first)

    @property
    def task(self) -> int:
        """The task's number (its class: ``afford.tasks.task_of(instance)``)."""
        return self.config.task
