"""The hand-designed samplers: what a careful engineer writes without measuring the world.

- Pickup: stand on a ring around the object's centre, facing it, within the visibility range.
- Drop: put the hand straight above the target, assuming the object is held at its centre in its
  canonical orientation (its x axis along the agent's heading), and release it low enough to
  land softly yet high enough that any grip clears the surface.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from afford.config import WorldConfig
from afford.geometry.agent import agent_for_hand
from afford.geometry.poses import AgentPose, Pose, wrap_angle
from afford.scene import ObjectState, Observation


@dataclass(frozen=True)
class HandSampler:
    world: WorldConfig = WorldConfig()
    ring_min: float = 0.5
    ring_max: float = 1.3
    clearance: float = 0.03
    name: str = "hand"

    def can(self, obj: ObjectState, action: str) -> bool:
        return obj.pickupable

    def pick_positions(
        self, obj: ObjectState, obs: Observation, *, rng: np.random.Generator
    ) -> Iterator[AgentPose]:
        cx, cy = obj.pose.x, obj.pose.y
        while True:
            radius = rng.uniform(self.ring_min, min(self.ring_max, self.world.visibility_range))
            angle = rng.uniform(-math.pi, math.pi)
            x, y = cx + radius * math.cos(angle), cy + radius * math.sin(angle)
            yield AgentPose(float(x), float(y), wrap_angle(angle + math.pi))

    def drop_positions(
        self, obj: ObjectState, target: Pose, obs: Observation, *, rng: np.random.Generator
    ) -> Iterator[tuple[AgentPose, float]]:
        # the lowest the hand goes is a known limit of the agent's body
        hand_height = max(target.z + obj.half_extents[2] + self.clearance, self.world.min_hand_height)
        while True:
            # A box looks the same turned by half a turn, so either heading gives the target yaw.
            yaw = wrap_angle(target.yaw + math.pi * int(rng.integers(2)))
            yield agent_for_hand(target.xy, yaw, self.world.hand_reach), float(hand_height)
