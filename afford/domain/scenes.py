"""Scene generators for the three tasks: a seed in, a TaskInstance out (pure, no pybullet).

Objects are scattered with conservative bounding-circle spacing, so nothing starts overlapping,
and every random draw comes from the Generator passed in.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from afford.config import Catalogue
from afford.domain.tasks import TaskConfig, TaskInstance
from afford.geometry.placement import Region
from afford.geometry.poses import AgentPose, Pose
from afford.scene import FurnitureSpec, ObjectSpec, SceneSpec

WALL_MARGIN = 0.1  # keep bodies this far from the walls
AGENT_CLEARANCE = 0.25  # free space around the agent's disc at the start
SCENE_RETRIES = 20  # generation attempts per seed before a SceneError reaches the caller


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


def _radius(size) -> float:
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
            self.layout.add(x, y, _radius(size))

    def scatter_furniture(self, count: int) -> None:
        for _ in range(count):
            ftype = str(self.rng.choice(self.config.furniture))
            size = self.catalogue.furniture[ftype].size
            x, y = self.layout.sample(_radius(size), rng=self.rng, margin=0.6)
            self.add_furniture(ftype, x, y, float(self.rng.integers(4)) * math.pi / 2)

    def add_object(self, otype: str, x: float, y: float, yaw: float, prefix: str | None = None) -> str:
        size = self.catalogue.objects[otype].size
        name = f"{prefix or otype}_{len(self.objects)}"
        self.objects.append(ObjectSpec(name, otype, Pose.from_xyz_yaw(x, y, size[2] / 2, yaw)))
        self.layout.add(x, y, _radius(size))
        return name

    def scatter_object(self, otype: str, prefix: str | None = None, margin: float = 0.05,
                       near: tuple[float, float, float, float] | None = None) -> str:
        r = _radius(self.catalogue.objects[otype].size)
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
            r = _radius(self.catalogue.objects[otype].size)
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


def _reserve_region(builder: SceneBuilder, region: Region) -> None:
    builder.layout.add(region.center[0], region.center[1], math.hypot(*region.half_size))


def generate_task1(config: TaskConfig, catalogue: Catalogue, *, seed: int, rng: np.random.Generator) -> TaskInstance:
    b = SceneBuilder(config, catalogue, rng=rng)
    b.scatter_furniture(config.furniture_count)
    hx, hy = config.region_size[0] / 2, config.region_size[1] / 2
    cx, cy = b.layout.sample(math.hypot(hx, hy), rng=rng, margin=0.45)
    region = Region("goal", (cx, cy), (hx, hy), 0.0)
    _reserve_region(b, region)
    target = b.scatter_object(str(rng.choice(config.targets)), prefix="target", margin=0.4,
                              near=(cx, cy, 1.5, 4.0))
    agent = b.place_agent()
    b.scatter_distractors(forbid=[region])
    return TaskInstance(config, seed, b.scene(agent), target, goal_region=region)


# The enclosure of task 2, in its own frame: the gap faces +x. Pieces: (furniture type, x, y, yaw).
_ENCLOSURE = (
    ("sofa", 0.0, -1.2, 0.0),
    ("sofa", 0.0, 1.2, 0.0),
    ("sofa", -1.2, 0.0, math.pi / 2),
    ("bench", 1.0, -0.8, math.pi / 2),
    ("bench", 1.0, 0.8, math.pi / 2),
)
_ENCLOSURE_RADIUS = 1.85  # bounding disc of the whole enclosure
_INTERIOR_HALF = 0.78  # the free floor inside is about 1.6 x 1.6 m
_GAP_X = 1.0  # the gap (0.6 m wide, between the benches) is centred at (1.0, 0) in the frame


def generate_task2(config: TaskConfig, catalogue: Catalogue, *, seed: int, rng: np.random.Generator) -> TaskInstance:
    b = SceneBuilder(config, catalogue, rng=rng)
    half = config.world.room_size / 2
    for _ in range(500):
        turn = int(rng.integers(4))
        yaw = turn * math.pi / 2
        lim = half - _ENCLOSURE_RADIUS - WALL_MARGIN
        ex, ey = (float(v) for v in rng.uniform(-lim, lim, size=2))
        gx, gy = ex + _GAP_X * math.cos(yaw), ey + _GAP_X * math.sin(yaw)
        # the gap must open onto at least 2.2 m of free floor for the target
        ox, oy = gx + 2.2 * math.cos(yaw), gy + 2.2 * math.sin(yaw)
        if abs(ox) < half - 0.3 and abs(oy) < half - 0.3:
            break
    else:
        raise SceneError("could not place the enclosure")
    c, s = math.cos(yaw), math.sin(yaw)
    for ftype, fx, fy, fyaw in _ENCLOSURE:
        b.add_furniture(ftype, ex + c * fx - s * fy, ey + s * fx + c * fy, yaw + fyaw)
    b.layout.add(ex, ey, _INTERIOR_HALF * math.sqrt(2))  # nothing else may start inside
    interior = Region("interior", (ex, ey), (_INTERIOR_HALF, _INTERIOR_HALF), 0.0)
    # the blocker fills the gap; the agent stands inside, facing anywhere
    blocker_type = str(rng.choice(config.blockers))
    blocker = f"blocker_{len(b.objects)}"
    size = catalogue.objects[blocker_type].size
    b.objects.append(ObjectSpec(blocker, blocker_type, Pose.from_xyz_yaw(gx, gy, size[2] / 2, yaw)))
    for _ in range(500):
        ax, ay = (float(v) for v in rng.uniform(-0.45, 0.45, size=2))
        if ax < 0.3:  # keep clear of the blocker in the gap
            break
    agent = AgentPose(ex + c * ax - s * ay, ey + s * ax + c * ay, float(rng.uniform(-math.pi, math.pi)))
    # the target lies outside, beyond the reach of every pose inside the enclosure
    reach = config.world.visibility_range + 0.15
    target_type = str(rng.choice(config.targets))
    radius = _radius(catalogue.objects[target_type].size)
    for _ in range(200):
        tx, ty = b.layout.sample(radius, rng=rng, margin=0.3, near=(gx, gy, 1.4, 2.2))
        lx, ly = c * (tx - ex) + s * (ty - ey), -s * (tx - ex) + c * (ty - ey)
        inner = _INTERIOR_HALF - config.world.agent_radius
        if math.hypot(max(0.0, abs(lx) - inner), max(0.0, abs(ly) - inner)) > reach:
            break
    else:
        raise SceneError("could not place the target out of reach of the enclosure")
    target = b.add_object(target_type, tx, ty, rng.uniform(-math.pi, math.pi), prefix="target")
    b.scatter_distractors()
    return TaskInstance(config, seed, b.scene(agent), target, interior=interior, blocker=blocker)


def generate_task3(config: TaskConfig, catalogue: Catalogue, *, seed: int, rng: np.random.Generator) -> TaskInstance:
    b = SceneBuilder(config, catalogue, rng=rng)
    b.scatter_furniture(config.furniture_count)
    target_type = str(rng.choice(config.targets))
    support_type = str(rng.choice(config.supports))
    support_size = catalogue.objects[support_type].size
    target_size = catalogue.objects[target_type].size
    gx, gy = b.layout.sample(0.7, rng=rng, margin=0.3)
    b.layout.add(gx, gy, 0.7)
    goal = Pose.from_xyz_yaw(gx, gy, support_size[2] + target_size[2] / 2, float(rng.uniform(-math.pi, math.pi)))
    support = b.scatter_object(support_type, prefix="support", margin=0.3, near=(gx, gy, 1.2, 3.0))
    target = b.scatter_object(target_type, prefix="target", margin=0.3, near=(gx, gy, 1.2, 3.0))
    agent = b.place_agent()
    b.scatter_distractors()
    return TaskInstance(config, seed, b.scene(agent), target, support=support, goal_pose=goal)


GENERATORS = {1: generate_task1, 2: generate_task2, 3: generate_task3}


def generate(config: TaskConfig, catalogue: Catalogue, *, seed: int) -> TaskInstance:
    """The episode of `config` for `seed`: same seed, same scene."""
    rng = np.random.Generator(np.random.PCG64(np.random.SeedSequence([seed, config.task, 0])))
    for _ in range(SCENE_RETRIES - 1):
        try:
            return GENERATORS[config.task](config, catalogue, seed=seed, rng=rng)
        except SceneError:
            continue  # the same generator, further along: still deterministic for the seed
    return GENERATORS[config.task](config, catalogue, seed=seed, rng=rng)
