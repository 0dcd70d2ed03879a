"""The scene builder the tasks' generators share (pure, no pybullet); each task's generator is in
afford/tasks.

Objects are scattered with conservative bounding-circle spacing, so nothing starts overlapping,
and every random draw comes from the Generator passed in.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from afford.config import Catalogue
from afford.geometry.placement import Region
from afford.geometry.poses import AgentPose, Pose
from afford.scene import FurnitureSpec, ObjectSpec, SceneSpec
from afford.tasks.config import TaskConfig

WALL_MARGIN = 0.1  # keep bodies this far from the walls
AGENT_CLEARANCE = 0.25  # free space around the agent's disc at the start


class SceneError(RuntimeError):
    """No scene satisfying the task's constraints was found for this seed."""


@dataclass(frozen=True)
class _Disc:
    x: float
    y: float
    r: float


class _Layout:
    """Bounding discs of what is already placed, for rejection sampling of new positions."""

    def __init__(self, room_size: float):
        self.half = room_size / 2
        self.discs: list[_Disc] = []

    def free(self, x: float, y: float, r: float, margin: float = 0.05) -> bool:
        if abs(x) > self.half - r - WALL_MARGIN or abs(y) > self.half - r - WALL_MARGIN:
            return False
        return all(math.hypot(x - d.x, y - d.y) >= r + d.r + margin for d in self.discs)

    def add(self, x: float, y: float, r: float) -> None:
        self.discs.append(_Disc(x, y, r))

    def sample(self, r: float, *, rng: np.random.Generator, margin: float = 0.05,
               tries: int = 500, near: tuple[float, float, float, float] | None = None) -> tuple[float, float]:
        """A free centre for a disc of radius r; `near` = (cx, cy, rmin, rmax) restricts it to an annulus."""
        for _ in range(tries):
            if near is None:
                lim = self.half - r - WALL_MARGIN
                x, y = rng.uniform(-lim, lim, size=2)
            else:
                cx, cy, rmin, rmax = near
                rad, ang = rng.uniform(rmin, rmax), rng.uniform(-math.pi, math.pi)
                x, y = cx + rad * math.cos(ang), cy + rad * math.sin(ang)
            if self.free(float(x), float(y), r, margin):
                return float(x), float(y)
        raise SceneError(f"could not place a body of radius {r:.2f} m")


def disc_radius(size) -> float:
    return 0.5 * math.hypot(size[0], size[1])


class SceneBuilder:
    """Accumulates furniture and objects for one scene."""

    def __init__(self, config: TaskConfig, catalogue: Catalogue, *, rng: np.random.Generator):
        self.config, self.catalogue, self.rng = config, catalogue, rng
        self.layout = _Layout(config.world.room_size)
        self.furniture: list[FurnitureSpec] = []
        self.objects: list[ObjectSpec] = []

    def add_furniture(self, ftype: str, x: float, y: float, yaw: float, reserve: bool = True) -> None:
        size = self.catalogue.furniture[ftype].size
        name = f"{ftype}_{len(self.furniture)}"
        self.furniture.append(FurnitureSpec(name, ftype, Pose.from_xyz_yaw(x, y, size[2] / 2, yaw)))
        if reserve:
            self.layout.add(x, y, disc_radius(size))

    def scatter_furniture(self, count: int) -> None:
        for _ in range(count):
            ftype = str(self.rng.choice(self.config.furniture))
            size = self.catalogue.furniture[ftype].size
            x, y = self.layout.sample(disc_radius(size), rng=self.rng, margin=0.6)
            self.add_furniture(ftype, x, y, float(self.rng.integers(4)) * math.pi / 2)

    def add_object(self, otype: str, x: float, y: float, yaw: float, prefix: str | None = None) -> str:
        size = self.catalogue.objects[otype].size
        name = f"{prefix or otype}_{len(self.objects)}"
        self.objects.append(ObjectSpec(name, otype, Pose.from_xyz_yaw(x, y, size[2] / 2, yaw)))
        self.layout.add(x, y, disc_radius(size))
        return name

    def scatter_object(self, otype: str, prefix: str | None = None, margin: float = 0.05,
                       near: tuple[float, float, float, float] | None = None) -> str:
        r = disc_radius(self.catalogue.objects[otype].size)
        x, y = self.layout.sample(r, rng=self.rng, margin=margin, near=near)
        return self.add_object(otype, x, y, self.rng.uniform(-math.pi, math.pi), prefix)

    def place_agent(self, near: tuple[float, float, float, float] | None = None) -> AgentPose:
        r = self.config.world.agent_radius + AGENT_CLEARANCE
        x, y = self.layout.sample(r, rng=self.rng, near=near)
        self.layout.add(x, y, r)
        return AgentPose(x, y, float(self.rng.uniform(-math.pi, math.pi)))

    def scatter_distractors(self, forbid: list[Region] = ()) -> None:
        for _ in range(self.config.distractors):
            otype = str(self.rng.choice(self.config.distractor_types))
            r = disc_radius(self.catalogue.objects[otype].size)
            for _ in range(200):
                x, y = self.layout.sample(r, rng=self.rng, margin=0.1)
                if not any(_near_region(reg, x, y, r + 0.1) for reg in forbid):
                    break
            else:
                raise SceneError("could not place a distractor outside the task's regions")
            self.add_object(otype, x, y, self.rng.uniform(-math.pi, math.pi), prefix="distractor")

    def scene(self, agent: AgentPose) -> SceneSpec:
        return SceneSpec(tuple(self.furniture), tuple(self.objects), agent, self.config.world.room_size)


def _near_region(region: Region, x: float, y: float, margin: float) -> bool:
    return (abs(x - region.center[0]) < region.half_size[0] + margin
            and abs(y - region.center[1]) < region.half_size[1] + margin)


def reserve_region(builder: SceneBuilder, region: Region) -> None:
    builder.layout.add(region.center[0], region.center[1], math.hypot(*region.half_size))
