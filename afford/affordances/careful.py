"""The careful samplers: what a careful engineer writes from everything that can be perceived,
with no trials.

- Pickup: as the hand design (a ring around the object's centre, facing it).
- Drop: the object's pose in the hand is computed, not assumed.
  - Before the pickup it predicts the held pose from the perceived pivot (AI2-Thor's metadata
    ``position``: the point the hand will hold) and the hand's published canonical hold (the
    object's x axis along the heading, z up); with no pivot reported it assumes the centre.
  - Once the object is held, its perceived pose (box centre and axes) relative to the agent's
    hand is read from the Observation instead: that offset is where the hand holds it, whatever
    its grip. A plan made while holding (a replan) therefore uses the held pose itself.
  - The prediction and the re-read agree within 2 mm (plank, slab, mug, teddy; tested), so by
    default the method does not ask for a replan after pickup (``replan_after`` empty). Measured
    on the paper config's Task 3 (10 runs x 0/20 extra objects): with a replan after every pickup
    careful scored 0/20, because the replanned problem sees the support where it landed, not at
    the planned pose the goal stacks on, and every replan ran out of budget; without it, 19/20.
    ``CarefulSampler(replan_after=frozenset({"pick"}))`` gives the replanning variant.
  - The agent's heading is chosen so that the held box's axes line up with the target's (either
    of the two headings half a turn apart), and the hand releases as low as it can go: the lowest
    height at which the object's bottom clears the target's, and never below the hand's limit.

- Open / close (cabinets; afford.affordances.careful_door): positions around the handle that the
  careful engineer checks against what the door will do, from the perceived carcass and door boxes:
  out of the door's swept disc (with whatever the hand may hold), the handle within the visibility
  range and the field of view, and a clear ray from the eye to the handle past everything perceived
  and past the hand.

It never reads simulator state: no grip, centre of mass, mass or mesh; only the Observation.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from afford.affordances.careful_door import door_positions
from afford.affordances.hand import DOOR_ACTIONS, HandSampler
from afford.config import WorldConfig
from afford.geometry.agent import agent_for_hand, hand_point
from afford.geometry.poses import AgentPose, Pose, wrap_angle
from afford.scene import ObjectState, Observation


@dataclass(frozen=True)
class HeldOffset:
    """Where an object sits in the hand, in the agent's frame: its box centre relative to the hand
    point (x forward, y left, z up) and its yaw relative to the agent's heading."""

    centre: tuple[float, float, float]
    yaw: float


def held_offset(obj: ObjectState, obs: Observation, world: WorldConfig, hand_height: float) -> HeldOffset:
    """The offset of the held `obj` from the hand, read from its perceived pose (the agent holds
    it at `hand_height`)."""
    agent = obs.agent
    hand = hand_point(agent, world.hand_reach, hand_height)
    d = np.asarray(obj.pose.position, dtype=float) - hand
    c, s = math.cos(agent.yaw), math.sin(agent.yaw)
    local = (c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2])
    return HeldOffset(tuple(float(v) for v in local), wrap_angle(obj.pose.yaw - agent.yaw))


def predicted_offset(obj: ObjectState) -> HeldOffset:
    """The offset the hand's canonical hold will give `obj` (resting upright), from its perceived
    pivot: the centre sits at hand - R(heading) @ pivot_local, its x axis along the heading."""
    if obj.pivot is None:
        return HeldOffset((0.0, 0.0, 0.0), 0.0)
    d = np.asarray(obj.pivot, dtype=float) - np.asarray(obj.pose.position, dtype=float)
    local = obj.pose.rotation().T @ d  # the pivot in the object's own frame
    return HeldOffset(tuple(float(-v) for v in local), 0.0)


@dataclass(frozen=True)
class CarefulSampler:
    world: WorldConfig = WorldConfig()
    clearance: float = 0.02  # m between the object's bottom and the target's at release
    name: str = "careful"
    replan_after: frozenset[str] = frozenset()  # see the module's docstring

    def can(self, obj: ObjectState, action: str) -> bool:
        if action in DOOR_ACTIONS:
            return obj.openable
        return obj.pickupable

    def pick_positions(
        self, obj: ObjectState, obs: Observation, *, rng: np.random.Generator
    ) -> Iterator[AgentPose]:
        return HandSampler(self.world).pick_positions(obj, obs, rng=rng)

    def offset(self, obj: ObjectState, obs: Observation) -> HeldOffset:
        """The held pose of `obj` if it is held now, else the one its pivot predicts."""
        seen = obs.object(obj.name)  # the streams pass `obj` at the target pose: read it afresh
        if obs.holding == obj.name:
            return held_offset(seen, obs, self.world, self.world.default_hand_height)
        return predicted_offset(seen)

    def drop_positions(
        self, obj: ObjectState, target: Pose, obs: Observation, *, rng: np.random.Generator
    ) -> Iterator[tuple[AgentPose, float]]:
        off = self.offset(obj, obs)
        # the centre must rest at target.z; at release it is `clearance` higher
        lowest = target.z + self.clearance - off.centre[2]
        hand_height = min(max(lowest, self.world.min_hand_height), self.world.max_hand_height)
        dx, dy = off.centre[0], off.centre[1]
        while True:
            yaw = wrap_angle(target.yaw - off.yaw + math.pi * int(rng.integers(2)))
            c, s = math.cos(yaw), math.sin(yaw)
            hand_xy = np.array((target.x - (c * dx - s * dy), target.y - (s * dx + c * dy)))
            yield agent_for_hand(hand_xy, yaw, self.world.hand_reach), float(hand_height)

    def open_positions(self, cab: ObjectState, obs: Observation, *, rng: np.random.Generator) -> Iterator[AgentPose]:
        return door_positions(cab, obs, 0.0, self.world, rng=rng)

    def close_positions(self, cab: ObjectState, obs: Observation, *, rng: np.random.Generator) -> Iterator[AgentPose]:
        return door_positions(cab, obs, 1.0, self.world, rng=rng)
