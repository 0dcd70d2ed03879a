"""Held-out success of a sampler: one draw per trial, executed in an empty room.

- pickup: the object at a random pose (random yaw unless fixed); the sampler proposes one agent
  pose from the perceived Observation; success = World.pickup ok.
- drop: a random target rest pose on the floor (upright, random yaw unless fixed); the sampler
  proposes one (agent pose, hand height); the object is held there and dropped; success = it came
  to rest upright within ``DROP_TOLERANCE`` (xy) of the target.

Trials use generators derived with purpose "evaluate", so they never reuse the training draws,
and the same (seed, type, action) gives the same targets and release noise for every sampler:
the comparison between samplers is paired.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from afford.affordances.base import AffordanceSampler
from afford.affordances.collection import (
    OBJECT,
    UPRIGHT_COS,
    WALL_MARGIN,
    central_half_width,
    empty_room,
    generator_for,
)
from afford.affordances.models import AffordanceModel
from afford.config import Catalogue, WorldConfig
from afford.geometry.poses import Pose

DROP_TOLERANCE = 0.05  # m


@dataclass(frozen=True)
class HeldOut:
    sampler: str
    object_type: str
    action: str
    successes: int
    trials: int

    @property
    def rate(self) -> float:
        return self.successes / self.trials if self.trials else 0.0

    @property
    def stderr(self) -> float:
        r = self.rate
        return math.sqrt(r * (1 - r) / self.trials) if self.trials else 0.0


def held_out_success(
    sampler: AffordanceSampler,
    catalogue: Catalogue,
    object_type: str,
    action: str,
    *,
    trials: int,
    seed: int,
    world: WorldConfig | None = None,
    yaw: float | None = None,
    purpose: str = "evaluate",
) -> HeldOut:
    """Success rate of `sampler` over `trials` fresh trials (`yaw` fixes the object's or the
    target's yaw; None draws it uniformly). `purpose` names the stream of trials: "evaluate" for
    reported rates, "select" for choosing a bandwidth, so the two never share a trial."""
    from afford.sim import World  # pybullet only here

    world = world or WorldConfig()
    kind = catalogue.objects[object_type]
    half_z = kind.half_extents[2]
    rng = generator_for(seed, object_type, action, purpose)
    world_rng, scene_rng, sampler_rng = rng.spawn(3)
    a = central_half_width(world, WALL_MARGIN)
    wins = 0
    with World(empty_room(catalogue, object_type, world), catalogue, world, rng=world_rng) as w:
        for _ in range(trials):
            x, y = scene_rng.uniform(-a, a, size=2)
            theta = scene_rng.uniform(-math.pi, math.pi) if yaw is None else float(yaw)
            pose = Pose.from_xyz_yaw(x, y, half_z, theta)
            w.set_object_pose(OBJECT, pose)
            obs = w.perceive()
            obj = obs.object(OBJECT)
            if not sampler.can(obj, action):
                continue
            if action == "pickup":
                agent = next(iter(sampler.pick_positions(obj, obs, rng=sampler_rng)))
                w.set_agent(agent)
                wins += w.pickup(OBJECT).ok
                w.set_object_pose(OBJECT, pose)  # let go if it was picked up
            elif action == "drop":
                # The object is put aside (it will be held); the target is where it should rest.
                w.set_object_pose(OBJECT, Pose.from_xyz_yaw(-a, -a, half_z))
                agent, height = next(iter(sampler.drop_positions(obj, pose, obs, rng=sampler_rng)))
                w.set_agent(agent)
                w.hold(OBJECT, height)
                if w.drop(height).ok:
                    rest = w.object_pose(OBJECT)
                    near = math.hypot(rest.x - pose.x, rest.y - pose.y) <= DROP_TOLERANCE
                    wins += bool(near and rest.upright_cosine() > UPRIGHT_COS)
                else:
                    w.set_object_pose(OBJECT, pose)
            else:
                raise ValueError(f"unknown action {action!r}")
    return HeldOut(getattr(sampler, "name", type(sampler).__name__), object_type, action, wins, trials)


def success_scorer(
    catalogue: Catalogue,
    object_type: str,
    action: str,
    *,
    trials: int,
    seed: int,
    world: WorldConfig | None = None,
) -> Callable[[AffordanceModel], float]:
    """A candidate model -> the learned sampler's success rate on `trials` validation trials
    (purpose "select": disjoint from the trials the reported rates use)."""
    from afford.affordances.learned import LearnedSampler

    world = world or WorldConfig()

    def score(model: AffordanceModel) -> float:
        sampler = LearnedSampler({(object_type, action): model}, world)
        return held_out_success(
            sampler, catalogue, object_type, action, trials=trials, seed=seed, world=world,
            purpose="select",
        ).rate

    return score
