"""The hand-designed samplers: what a careful engineer writes without measuring the world.

- Pickup: stand on a ring around the object's centre, facing it, within the visibility range.
- Drop: put the hand straight above the target, assuming the object is held at its centre in its
  canonical orientation (its x axis along the agent's heading), and release it low enough to
  land softly yet high enough that any grip clears the surface.
- Open / close (cabinets): stand on a ring around the door's handle (0.5-1.3 m, within the
  visibility range), on the door's outer side, facing the handle turned 30-40 deg to one side (so
  something held does not hide it). Nothing checks the door's swing: that is the quick design.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from afford.config import WorldConfig
from afford.geometry.agent import agent_for_hand
from afford.geometry.door import cabinet_parts, handle_at
from afford.geometry.poses import AgentPose, Pose, wrap_angle
from afford.scene import ObjectState, Observation

DOOR_ACTIONS = ("open", "close")
RING = (0.5, 1.3)  # m from the handle: where the hand design stands to open or close
VIEW_MARGIN = 0.05  # m kept inside the visibility range
# Held objects hide what lies behind them (AI2-Thor: the hand is always in the camera's view), and
# the eye looks down on a handle over the hand. So the agent faces the handle turned by this much
# to one side, and the ray to the handle passes beside whatever it holds (within a 90 deg view).
ASIDE = (math.radians(30), math.radians(40))


def door_ring(cab: ObjectState, obs: Observation, openness: float, world: WorldConfig, *,
              rng: np.random.Generator) -> Iterator[AgentPose]:
    """Endless agent poses on the ring around the handle of `cab`'s door at `openness`, on its
    outer side, facing the handle turned ASIDE to one side."""
    _, door = cabinet_parts(obs, cab.name)
    handle, normal = handle_at(cab, door, openness)
    reach = min(RING[1], world.visibility_range - VIEW_MARGIN)
    while True:
        radius = rng.uniform(RING[0], reach)
        angle = rng.uniform(-math.pi, math.pi)
        offset = np.array((math.cos(angle), math.sin(angle)))
        if offset @ normal < 0.2:  # behind the door, or edge-on: the door hides its handle
            continue
        x, y = handle + radius * offset
        aside = rng.choice((-1.0, 1.0)) * rng.uniform(*ASIDE)
        yield AgentPose(float(x), float(y), float(math.atan2(-offset[1], -offset[0]) + aside))


@dataclass(frozen=True)
class HandSampler:
    world: WorldConfig = WorldConfig()
    ring_min: float = 0.5
    ring_max: float = 1.3
    clearance: float = 0.03
    name: str = "hand"

    def can(self, obj: ObjectState, action: str) -> bool:
        if action in DOOR_ACTIONS:
            return obj.openable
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

    def open_positions(self, cab: ObjectState, obs: Observation, *, rng: np.random.Generator) -> Iterator[AgentPose]:
        """Endless agent poses from which `cab`'s closed door may be opened."""
        return door_ring(cab, obs, 0.0, self.world, rng=rng)

    def close_positions(self, cab: ObjectState, obs: Observation, *, rng: np.random.Generator) -> Iterator[AgentPose]:
        """Endless agent poses from which `cab`'s open door may be closed."""
        return door_ring(cab, obs, 1.0, self.world, rng=rng)
