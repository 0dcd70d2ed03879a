"""Held-out success of a sampler: one draw per trial, executed in an empty room.

Each trial draws a random pose on the floor (random yaw unless fixed): where the object is
(pickup) or where it should come to rest (drop). The action's learning part (afford/actions/)
then lets the sampler propose once from the perceived Observation and says whether it worked.

Trials use generators derived with purpose "evaluate", so they never reuse the training draws,
and the same (seed, type, action) gives the same targets and release noise for every sampler:
the comparison between samplers is paired.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from afford.actions import LearningRoom, learning
from afford.actions.room import OBJECT, WALL_MARGIN, central_half_width, empty_room
from afford.affordances.base import AffordanceSampler
from afford.affordances.collection import generator_for
from afford.affordances.model import AffordanceModel
from afford.config import Catalogue, WorldConfig
from afford.geometry.poses import Pose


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
    part = learning(action)
    kind = catalogue.objects[object_type]
    world_rng, scene_rng, sampler_rng = generator_for(seed, object_type, action, purpose).spawn(3)
    a = central_half_width(world, WALL_MARGIN)
    wins = 0
    with World(empty_room(catalogue, object_type, world), catalogue, world, rng=world_rng) as w:
        room = LearningRoom(w, kind, world, OBJECT)
        for _ in range(trials):
            x, y = scene_rng.uniform(-a, a, size=2)
            theta = scene_rng.uniform(-math.pi, math.pi) if yaw is None else float(yaw)
            pose = Pose.from_xyz_yaw(x, y, room.half_z, theta)
            w.set_object_pose(OBJECT, pose)
            obs = w.perceive()
            obj = obs.object(OBJECT)
            if sampler.can(obj, action):
                wins += part.trial(room, sampler, obj, pose, obs, rng=sampler_rng)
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
