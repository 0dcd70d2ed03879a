"""Task 3: the goal is a pose in mid-air; build a support under it first, then drop the target
on top (8 steps)."""

from __future__ import annotations

import numpy as np

from afford.config import Catalogue
from afford.geometry.landing import landing_error
from afford.geometry.poses import Pose
from afford.scene import Observation
from afford.tasks.base import Marker, Task, Verdict
from afford.tasks.config import TaskConfig, TaskInstance
from afford.tasks.scenes import SceneBuilder


class StackInMidAir(Task):
    id = 3
    name = "stack to a mid-air pose"
    steps = 8

    def generate(self, config: TaskConfig, catalogue: Catalogue, *, seed: int,
                 rng: np.random.Generator) -> TaskInstance:
        b = SceneBuilder(config, catalogue, rng=rng)
        b.scatter_furniture(config.furniture_count)
        target_type = str(rng.choice(config.targets))
        support_type = str(rng.choice(config.supports))
        support_size = catalogue.objects[support_type].size
        target_size = catalogue.objects[target_type].size
        gx, gy = b.layout.sample(0.7, rng=rng, margin=0.3)
        b.layout.add(gx, gy, 0.7)
        goal = Pose.from_xyz_yaw(gx, gy, support_size[2] + target_size[2] / 2,
                                 float(rng.uniform(-np.pi, np.pi)))
        support = b.scatter_object(support_type, prefix="support", margin=0.3, near=(gx, gy, 1.2, 3.0))
        target = b.scatter_object(target_type, prefix="target", margin=0.3, near=(gx, gy, 1.2, 3.0))
        agent = b.place_agent()
        b.scatter_distractors()
        return TaskInstance(config, seed, b.scene(agent), target, support=support, goal_pose=goal)

    def facts(self, instance: TaskInstance) -> list[tuple]:
        return [("Support", instance.support), ("MidAir", instance.target, instance.goal_pose),
                ("Pose", instance.target, instance.goal_pose)]

    def goal(self, instance: TaskInstance) -> tuple:
        return ("AtPose", instance.target, instance.goal_pose)

    def judge(self, world, instance: TaskInstance) -> Verdict:
        cfg = instance.config
        landing = landing_error(world.object_pose(instance.target), instance.goal_pose)
        dxy, dz = landing.xy, abs(landing.dz)
        if world.holding == instance.target:
            return Verdict(False, "target still held")
        where = f"target rests {dxy * 100:.1f} cm (x-y), {dz * 100:.1f} cm (z) from the goal"
        if landing.within(cfg.tolerance_xy, cfg.tolerance_z):
            return Verdict(True, where)
        return Verdict(False, where + " pose")

    def markers(self, instance: TaskInstance, obs: Observation) -> list[Marker]:
        half = obs.object(instance.target).half_extents
        return [Marker(instance.goal_pose, half, (0.2, 0.8, 0.3, 0.45))]
