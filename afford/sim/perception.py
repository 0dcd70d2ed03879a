"""What the agent can see: the visibility test of PickupObject, and the Observation."""

from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum

import numpy as np

from afford.config import WorldConfig
from afford.geometry.poses import AgentPose, Pose, wrap_angle
from afford.sim.bodies import RAY_MASK, Body
from afford.sim.quiet import pybullet as p

BOX_SHRINK = 0.8  # ray targets sit at the box corners pulled this far toward the centre
CYLINDER_SHRINK_XY = 0.6  # 0.6 * sqrt(2) < 1: a cylinder's shrunk corners lie inside it
MESH_SHRINK = 0.4


class Visibility(Enum):
    VISIBLE = "visible"
    OUT_OF_RANGE = "out of range"
    OUT_OF_VIEW = "outside the field of view"
    OCCLUDED = "occluded"


@dataclass(frozen=True)
class Sight:
    status: Visibility
    detail: str = ""
    blocker: int | None = None  # the body the centre ray hit first, when occluded


def ray_targets(body: Body, pose: Pose) -> np.ndarray:
    """The object's centre and its eight slightly shrunk box corners, in the world frame."""
    sx = sy = CYLINDER_SHRINK_XY if body.shape == "cylinder" else BOX_SHRINK
    sz = BOX_SHRINK
    if body.shape == "mesh":  # a mesh fills its box loosely: aim nearer its centre
        sx = sy = sz = MESH_SHRINK
    he = np.asarray(body.half_extents) * np.array((sx, sy, sz))
    signs = np.array([(i, j, k) for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)], dtype=float)
    local = np.vstack([np.zeros(3), signs * he])
    return np.asarray(pose.position) + local @ pose.rotation().T


def sight(client: int, config: WorldConfig, agent: AgentPose, body: Body, pose: Pose) -> Sight:
    """Range from the agent's axis, bearing within +-fov/2, then rays from the eye."""
    dx, dy = pose.x - agent.x, pose.y - agent.y
    distance = math.hypot(dx, dy)
    if distance > config.visibility_range:
        return Sight(
            Visibility.OUT_OF_RANGE,
            f"{distance:.2f} m from the agent's axis > visibility range {config.visibility_range:.2f} m",
        )
    bearing = wrap_angle(math.atan2(dy, dx) - agent.yaw) if distance > 1e-9 else 0.0
    half_fov = math.radians(config.field_of_view_deg) / 2
    if abs(bearing) > half_fov + 1e-12:
        return Sight(
            Visibility.OUT_OF_VIEW,
            f"bearing {math.degrees(bearing):.0f} deg, field of view +-{math.degrees(half_fov):.0f} deg",
        )
    targets = ray_targets(body, pose)
    eye = (agent.x, agent.y, config.eye_height)
    results = p.rayTestBatch(
        [eye] * len(targets), targets.tolist(), collisionFilterMask=RAY_MASK, physicsClientId=client
    )
    if any(hit[0] == body.body_id for hit in results):
        return Sight(Visibility.VISIBLE)
    blocker = results[0][0]
    return Sight(Visibility.OCCLUDED, "no ray from the eye reaches it", blocker if blocker >= 0 else None)
