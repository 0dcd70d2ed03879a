"""The careful open/close positions: what a careful engineer writes for OpenObject / CloseObject
from what can be perceived and the world's documented parameters, with no trials.

A candidate (drawn around the handle of the door at the openness the action starts from, facing
the handle within the field of view) is kept only if every check below passes:
- **Reach and view.** The handle is within ``visibility_range - VIEW_MARGIN`` of the agent's axis
  and within ``field_of_view / 2 - FOV_MARGIN`` of its heading (WorldConfig: AI2-Thor's 1.5 m and
  90 deg).
- **The swept disc.** The agent's disc, grown by SWING_CLEARANCE, misses the door at every
  openness between 0 and 1 (SWING_STEPS poses: the perceived carcass and door boxes give the hinge
  and the door's width). So does the hand's point (``hand_reach`` ahead, public kinematics) grown
  by what the hand may hold: the held object's perceived footprint radius, or, with the hand empty,
  the largest of the perceived pickupable objects' (it may be holding one by the time it acts).
- **A clear ray.** The segment from the eye (``eye_height``) to the handle misses the carcass, the
  door (up to the handle on its outer face), every other perceived box, and the box the hand may
  hold (centred at the hand point, ``default_hand_height``, sized as above).
- **Standing room.** The agent's disc misses every perceived footprint, the door included.

It reads only the Observation and the WorldConfig.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

from afford.config import WorldConfig
from afford.geometry.agent import hand_point
from afford.geometry.collision import agent_collides
from afford.geometry.door import cabinet_parts, door_at, handle_at, segment_hits_box
from afford.geometry.poses import AgentPose, Pose
from afford.scene import ObjectState, Observation

VIEW_MARGIN = 0.1  # m kept inside the visibility range
FOV_MARGIN = math.radians(5)  # rad kept inside the field of view
SWING_CLEARANCE = 0.05  # m between the agent's disc and the swinging door
SWING_STEPS = 19  # door poses checked along a swing (5 deg apart for a right angle)
NEAREST = 0.35  # m: the closest the agent's axis comes to the handle
MAX_REJECTS = 2000  # consecutive rejected candidates before the iterator gives up


def held_radius(obs: Observation) -> float:
    """The footprint radius of what the hand holds, or may hold: the held object's, else the
    largest of the perceived pickupable objects' (0 when there are none)."""
    if obs.holding is not None:
        objs = [obs.object(obs.holding)]
    else:
        objs = [o for o in obs.objects if o.pickupable]
    return max((math.hypot(o.half_extents[0], o.half_extents[1]) for o in objs), default=0.0)


def _held_box(q: AgentPose, radius: float, height: float, world: WorldConfig) -> ObjectState:
    hand = hand_point(q, world.hand_reach, world.default_hand_height)
    return ObjectState("held", "held", Pose(tuple(float(v) for v in hand)), (radius, radius, height),
                       movable=True, pickupable=True)


def door_positions(cab: ObjectState, obs: Observation, openness: float, world: WorldConfig, *,
                   rng: np.random.Generator) -> Iterator[AgentPose]:
    """Endless agent poses from which the door of `cab`, at `openness`, may be turned (see the
    module's checks); it ends after MAX_REJECTS candidates in a row fail them."""
    _, door = cabinet_parts(obs, cab.name)
    handle, normal = handle_at(cab, door, openness)
    handle3 = np.array((handle[0], handle[1], door.pose.z))
    swing = [door_at(cab, door, s) for s in np.linspace(0.0, 1.0, SWING_STEPS)]
    now = door_at(cab, door, openness)
    held_r = held_radius(obs)
    held_h = max((o.half_extents[2] for o in obs.objects if o.pickupable), default=0.0)
    others = [o for o in obs.objects if o.name not in (cab.name, door.name, obs.holding)]
    reach = world.visibility_range - VIEW_MARGIN
    half_fov = math.radians(world.field_of_view_deg) / 2 - FOV_MARGIN
    rejects = 0
    while rejects < MAX_REJECTS:
        q = _candidate(handle, normal, reach, half_fov, rng)
        if q is not None and _passes(q, handle3, cab, now, swing, others, held_r, held_h, world):
            rejects = 0
            yield q
        else:
            rejects += 1


def _candidate(handle, normal, reach: float, half_fov: float, rng: np.random.Generator) -> AgentPose | None:
    """A pose on the door's outer side within `reach` of the handle, the handle within the view."""
    r = math.sqrt(rng.uniform(NEAREST ** 2, reach ** 2))
    angle = math.atan2(normal[1], normal[0]) + rng.uniform(-math.pi / 2, math.pi / 2)
    x, y = handle + r * np.array((math.cos(angle), math.sin(angle)))
    yaw = angle + math.pi + rng.uniform(-half_fov, half_fov)
    return AgentPose(float(x), float(y), float(math.remainder(yaw, 2 * math.pi)))


def _passes(q: AgentPose, handle3, cab, door_now, swing, others, held_r: float, held_h: float,
            world: WorldConfig) -> bool:
    r = world.agent_radius
    if agent_collides(q, [cab, door_now, *others], radius=r):
        return False
    if agent_collides(q, swing, radius=r + SWING_CLEARANCE):
        return False
    hand = hand_point(q, world.hand_reach, world.default_hand_height)
    if held_r > 0 and agent_collides(AgentPose(float(hand[0]), float(hand[1]), q.yaw), swing,
                                     radius=held_r + SWING_CLEARANCE):
        return False
    eye = np.array((q.x, q.y, world.eye_height))
    ray = handle3 - eye
    end = handle3 - 0.01 * ray / np.linalg.norm(ray)  # stop short of the door's face
    blockers = [cab, door_now, *others]
    if held_r > 0:
        blockers.append(_held_box(q, held_r, held_h, world))
    return not any(segment_hits_box(eye, end, b) for b in blockers)
