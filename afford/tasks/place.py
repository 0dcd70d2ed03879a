"""Task 1: pick an object up and put it in a goal region (move, pick, move, drop)."""

from __future__ import annotations

import math

import numpy as np

from afford.config import Catalogue
from afford.geometry.boxes import footprint
from afford.geometry.placement import Region
from afford.geometry.poses import Pose
from afford.scene import Observation
from afford.tasks.base import REGION_TOLERANCE, Marker, Task, Verdict
from afford.tasks.config import TaskConfig, TaskInstance
from afford.tasks.scenes import SceneBuilder, reserve_region


class PlaceInRegion(Task):
    id = 1
    name = "place in region"
    steps = 4

    def generate(self, config: TaskConfig, catalogue: Catalogue, *, seed: int,
                 rng: np.random.Generator) -> TaskInstance:
        b = SceneBuilder(config, catalogue, rng=rng)
        b.scatter_furniture(config.furniture_count)
        hx, hy = config.region_size[0] / 2, config.region_size[1] / 2
        cx, cy = b.layout.sample(math.hypot(hx, hy), rng=rng, margin=0.45)
        region = Region("goal", (cx, cy), (hx, hy), 0.0)
        reserve_region(b, region)
        target = b.scatter_object(str(rng.choice(config.targets)), prefix="target", margin=0.4,
                                  near=(cx, cy, 1.5, 4.0))
        agent = b.place_agent()
        b.scatter_distractors(forbid=[region])
        return TaskInstance(config, seed, b.scene(agent), target, goal_region=region)

    def regions(self, instance: TaskInstance) -> dict[str, Region]:
        return {instance.goal_region.name: instance.goal_region}

    def facts(self, instance: TaskInstance) -> list[tuple]:
        region = instance.goal_region
        return [("Region", region.name), ("Placeable", instance.target, region.name)]

    def goal(self, instance: TaskInstance) -> tuple:
        return ("In", instance.target, instance.goal_region.name)

    def judge(self, world, instance: TaskInstance) -> Verdict:
        """The footprint rule decides: the target, not held, lies with its whole floor footprint in
        the goal region (within REGION_TOLERANCE). The centre rule (its box centre above the
        region) is recorded beside it, as `rules["centre"]`."""
        target = world.perceive().object(instance.target)
        region = instance.goal_region
        if world.holding == instance.target:
            return Verdict(False, "target still held", {"footprint": False, "centre": False})
        rules = {"footprint": footprint_rule(target, region), "centre": centre_rule(target, region)}
        if not rules["footprint"]:
            return Verdict(False, f"target does not lie in the goal region ({beyond_edge(target, region)})", rules)
        return Verdict(True, "target lies in the goal region", rules)

    def markers(self, instance: TaskInstance, obs: Observation) -> list[Marker]:
        r = instance.goal_region
        return [Marker(Pose((r.center[0], r.center[1], r.z + 0.002)), (*r.half_size, 0.002))]


def footprint_rule(target, region: Region) -> bool:
    """Task 1's rule: the whole floor footprint of the target's box lies in the region."""
    return bool(region.contains_footprint(target.pose, target.half_extents, tol=REGION_TOLERANCE))


def centre_rule(target, region: Region) -> bool:
    """The looser rule: the target's box centre lies above the region."""
    return region.contains_point(target.pose.xy)


def beyond_edge(target, region) -> str:
    """How far the target's footprint reaches past the region's edge, in words."""
    d = np.abs(footprint(target.pose, target.half_extents) - np.asarray(region.center))
    over = np.clip(d - np.asarray(region.half_size), 0.0, None).max()
    return f"it reaches {over * 100:.1f} cm beyond the region's edge"
