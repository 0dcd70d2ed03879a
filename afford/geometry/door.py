"""A cabinet's hinged door as perception gives it: pure geometry from the carcass and door boxes.

A cabinet is perceived as its carcass box (its yaw = the way its front faces, +x of its frame) and
its door as a box named ``<cabinet>_door``. The door hangs on a vertical hinge at the front's -y
edge and turns outwards by up to DOOR_TURN (AI2-Thor's openness 1 = a right angle); its handle is on
the outer face, HANDLE_INSET from the free edge. The streams (afford.domain.cabinets), the samplers
(afford.affordances) and the open/close learning parts (afford.actions) all read the door this way.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from afford.geometry.poses import (
    AgentPose,
    Pose,
    planar_to_local,
    planar_to_world,
    quaternion_from_yaw,
)
from afford.scene import ObjectState, Observation

DOOR_TURN = math.pi / 2  # rad the door turns between openness 0 and 1
HANDLE_INSET = 0.05  # m from the door's free edge to its handle (the handle is on the outer face)


def door_name(cabinet: str) -> str:
    return f"{cabinet}_door"


def cabinet_parts(obs: Observation, cabinet: str) -> tuple[ObjectState, ObjectState]:
    """The perceived carcass and door of `cabinet`."""
    return obs.object(cabinet), obs.object(door_name(cabinet))


def frame(cab: ObjectState) -> tuple[np.ndarray, np.ndarray]:
    """The cabinet's planar frame: origin (x, y) and rotation (2 x 2)."""
    c, s = math.cos(cab.pose.yaw), math.sin(cab.pose.yaw)
    return np.array(cab.pose.xy), np.array(((c, -s), (s, c)))


def hinge_xy(cab: ObjectState, door: ObjectState) -> np.ndarray:
    """The hinge's axis in x-y (world)."""
    hx, hy, _ = cab.half_extents
    origin, rot = frame(cab)
    return origin + rot @ np.array((hx + door.half_extents[0], -hy))


def door_at(cab: ObjectState, door: ObjectState, openness: float) -> ObjectState:
    """The door's box at `openness`."""
    hx, hy, _ = cab.half_extents
    t = door.half_extents[0]
    origin, rot = frame(cab)
    a = -openness * DOOR_TURN
    hinge = np.array((hx + t, -hy))
    centre = hinge + np.array((-math.sin(a) * hy, math.cos(a) * hy))
    xy = origin + rot @ centre
    pose = Pose((float(xy[0]), float(xy[1]), door.pose.z), quaternion_from_yaw(cab.pose.yaw + a))
    return dataclasses.replace(door, pose=pose)


def handle_at(cab: ObjectState, door: ObjectState, openness: float) -> tuple[np.ndarray, np.ndarray]:
    """(handle point in x-y, the door's outward normal) at `openness`."""
    hx, hy, _ = cab.half_extents
    t = door.half_extents[0]
    origin, rot = frame(cab)
    a = -openness * DOOR_TURN
    along = 2 * hy - HANDLE_INSET
    hinge = np.array((hx + t, -hy))
    point = hinge + np.array((-math.sin(a) * along + math.cos(a) * t, math.cos(a) * along + math.sin(a) * t))
    normal = rot @ np.array((math.cos(a), math.sin(a)))
    return origin + rot @ point, normal


def handle_frame(cab: ObjectState, door: ObjectState, openness: float) -> tuple[tuple[float, float], float]:
    """The handle's planar frame at `openness`: origin at the handle, x along the door's outward
    normal (so an agent in front of the door has dx > 0). The learned open/close models live here."""
    point, normal = handle_at(cab, door, openness)
    return (float(point[0]), float(point[1])), float(math.atan2(normal[1], normal[0]))


def to_handle_frame(agent: AgentPose, cab: ObjectState, door: ObjectState, openness: float) -> AgentPose:
    xy, yaw = handle_frame(cab, door, openness)
    return planar_to_local(agent, xy, yaw)


def from_handle_frame(local: AgentPose, cab: ObjectState, door: ObjectState, openness: float) -> AgentPose:
    xy, yaw = handle_frame(cab, door, openness)
    return planar_to_world(local, xy, yaw)


def segment_hits_box(a, b, box: ObjectState, margin: float = 0.0) -> bool:
    """Does the 3-D segment a -> b pass through `box` (its oriented box grown by `margin`)?"""
    rot = box.pose.rotation()
    centre = np.asarray(box.pose.position, dtype=float)
    p = rot.T @ (np.asarray(a, dtype=float) - centre)
    d = rot.T @ (np.asarray(b, dtype=float) - np.asarray(a, dtype=float))
    half = np.asarray(box.half_extents, dtype=float) + margin
    lo, hi = 0.0, 1.0
    for k in range(3):
        if abs(d[k]) < 1e-12:
            if abs(p[k]) > half[k]:
                return False
            continue
        t1, t2 = (-half[k] - p[k]) / d[k], (half[k] - p[k]) / d[k]
        lo, hi = max(lo, min(t1, t2)), min(hi, max(t1, t2))
        if lo > hi:
            return False
    return True
