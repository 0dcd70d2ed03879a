"""What every task is made of: a scene generator, the facts and goal it tells the planner, the
judgement of its goal from the final physical state, and the markers renders draw."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from afford.config import Catalogue
from afford.geometry.placement import Region
from afford.geometry.poses import Pose
from afford.scene import Observation
from afford.tasks.config import TaskConfig, TaskInstance

REGION_TOLERANCE = 0.01  # m: how far a footprint may reach past a goal region's edge


@dataclass(frozen=True)
class Verdict:
    """The judgement of a goal. `success` is the task's stated rule; `rules` holds the verdict
    of every rule the task reports (its stated one included), so tables can show how much the
    choice of rule matters."""

    success: bool
    reason: str
    rules: dict[str, bool] = field(default_factory=dict)


@dataclass(frozen=True)
class Marker:
    """A translucent box a render draws (a goal region, a goal pose); never part of physics."""

    pose: Pose
    half_extents: tuple[float, float, float]
    rgba: tuple[float, float, float, float] = (0.2, 0.8, 0.3, 0.5)


class Task:
    """One task family. Subclasses set `id` (the number configs and the CLI use), `name` and
    `steps` (the length of its shortest plan), and implement the methods below."""

    id: int
    name: str
    steps: int
    # Actions after whose success the episode runner perceives again and replans (task 5 looks
    # into a cabinet it opened). Empty: the task is fully observed.
    observe_after: frozenset[str] = frozenset()
    beyond_paper: bool = False  # not one of the paper's three tasks (tables mark its column)

    def generate(self, config: TaskConfig, catalogue: Catalogue, *, seed: int,
                 rng: np.random.Generator) -> TaskInstance:
        """One scene and goal; raises SceneError when this draw cannot satisfy the task."""
        raise NotImplementedError

    def regions(self, instance: TaskInstance) -> dict[str, Region]:
        """The named regions the region-placement stream samples in."""
        return {}

    def facts(self, instance: TaskInstance) -> list[tuple]:
        """The task's own initial facts (after those every task shares)."""
        return []

    def goal(self, instance: TaskInstance) -> tuple:
        raise NotImplementedError

    def goal_given(self, instance: TaskInstance, obs: Observation) -> tuple:
        """The goal to plan for, given what is perceived (a partially observed task's next
        subgoal); the goal itself by default."""
        return self.goal(instance)

    def judge(self, world, instance: TaskInstance) -> Verdict:
        """Is the goal true in the final physical state?"""
        raise NotImplementedError

    def markers(self, instance: TaskInstance, obs: Observation) -> list[Marker]:
        return []
