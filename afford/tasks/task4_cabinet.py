"""Task 4 (beyond the paper, from its action set): the target is inside a cabinet with a hinged
door. Open it, pick the target from inside, close the door, drop the target in a goal region
(8 steps: move, open, move, pick-inside, move, close, move, drop)."""

from __future__ import annotations

import math

import numpy as np

from afford.config import Catalogue
from afford.geometry.boxes import footprint
from afford.geometry.placement import Region
from afford.geometry.poses import Pose
from afford.scene import FurnitureSpec, ObjectSpec
from afford.tasks.base import Verdict
from afford.tasks.config import TaskConfig, TaskInstance
from afford.tasks.place import PlaceInRegion, beyond_edge, footprint_rule
from afford.tasks.scenes import SceneBuilder, SceneError, disc_radius, reserve_region

FRONT_CLEAR = 1.0  # m in front of a cabinet kept free at the start: room to open it and reach in
TARGET_TRIES = 50


def add_cabinet(b: SceneBuilder, cabinet_type: str, *, rng: np.random.Generator) -> str:
    """A cabinet at a free spot with any heading, the floor in front of it reserved."""
    kind = b.catalogue.cabinets[cabinet_type]
    d, w, h = kind.size
    r = disc_radius(kind.size)
    for _ in range(200):
        x, y = b.layout.sample(r, rng=rng, margin=0.3)
        yaw = float(rng.uniform(-math.pi, math.pi))
        fx, fy = x + (d / 2 + FRONT_CLEAR / 2) * math.cos(yaw), y + (d / 2 + FRONT_CLEAR / 2) * math.sin(yaw)
        if b.layout.free(fx, fy, FRONT_CLEAR / 2 + 0.1, margin=0.05):
            break
    else:
        raise SceneError("could not place a cabinet with free floor in front of it")
    name = f"{cabinet_type}_{len(b.furniture)}"
    b.furniture.append(FurnitureSpec(name, cabinet_type, Pose.from_xyz_yaw(x, y, h / 2, yaw)))
    b.layout.add(x, y, r)
    b.layout.add(fx, fy, FRONT_CLEAR / 2 + 0.1)
    return name


def put_inside(b: SceneBuilder, cabinet: str, object_type: str, *, prefix: str,
               rng: np.random.Generator) -> str:
    """An object resting on the cabinet's bottom panel, its footprint inside the walls."""
    spec = next(f for f in b.furniture if f.name == cabinet)
    kind = b.catalogue.cabinets[spec.type]
    size = b.catalogue.objects[object_type].size
    d, w, h = kind.size
    inner = np.array((d / 2 - kind.wall, w / 2 - kind.wall)) - 0.02
    c, s = math.cos(spec.pose.yaw), math.sin(spec.pose.yaw)
    for _ in range(TARGET_TRIES):
        lx, ly = rng.uniform(-0.3, 0.3, size=2) * inner
        yaw = float(rng.uniform(-math.pi, math.pi))
        local = Pose.from_xyz_yaw(lx, ly, 0.0, yaw)
        if np.all(np.abs(footprint(local, tuple(v / 2 for v in size))) <= inner):
            break
    else:
        raise SceneError(f"a {object_type} does not fit inside {cabinet}")
    x, y = spec.pose.x + c * lx - s * ly, spec.pose.y + s * lx + c * ly
    z = kind.wall + size[2] / 2
    name = f"{prefix}_{len(b.objects)}"
    b.objects.append(ObjectSpec(name, object_type, Pose.from_xyz_yaw(x, y, z, spec.pose.yaw + yaw)))
    return name


class CabinetTask(PlaceInRegion):
    """Task 1's region (facts, markers, footprint rule), with the target in a cabinet to open and close."""

    id = 4
    name = "take out of a cabinet"
    steps = 8
    beyond_paper = True

    def generate(self, config: TaskConfig, catalogue: Catalogue, *, seed: int,
                 rng: np.random.Generator) -> TaskInstance:
        b = SceneBuilder(config, catalogue, rng=rng)
        b.scatter_furniture(config.furniture_count)
        cabinet = add_cabinet(b, str(rng.choice(config.cabinets)), rng=rng)
        target = put_inside(b, cabinet, str(rng.choice(config.targets)), prefix="target", rng=rng)
        hx, hy = config.region_size[0] / 2, config.region_size[1] / 2
        cab = b.furniture[-1].pose
        cx, cy = b.layout.sample(math.hypot(hx, hy), rng=rng, margin=0.45, near=(cab.x, cab.y, 1.5, 3.5))
        region = Region("goal", (cx, cy), (hx, hy), 0.0)
        reserve_region(b, region)
        agent = b.place_agent()
        b.scatter_distractors(forbid=[region])
        return TaskInstance(config, seed, b.scene(agent), target, goal_region=region, cabinets=(cabinet,))

    def goal(self, instance: TaskInstance) -> tuple:
        return ("and", ("In", instance.target, instance.goal_region.name), ("IsClosed", instance.cabinets[0]))

    def judge(self, world, instance: TaskInstance) -> Verdict:
        if world.holding == instance.target:
            return Verdict(False, "target still held")
        target = world.perceive().object(instance.target)
        region, cabinet = instance.goal_region, instance.cabinets[0]
        if not footprint_rule(target, region):
            return Verdict(False, f"target does not lie in the goal region ({beyond_edge(target, region)})")
        openness = world.openness(cabinet)
        if openness > 0.0:
            return Verdict(False, f"target lies in the goal region, but {cabinet} is left open ({openness:.2f})")
        return Verdict(True, f"target lies in the goal region and {cabinet} is closed")
