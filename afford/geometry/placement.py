"""Placement on surfaces: regions, random placements inside them, and support poses for stacking."""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from afford.geometry.boxes import HalfExtents, boxes_overlap, footprint, z_interval
from afford.geometry.collision import point_in_polygon
from afford.geometry.poses import Pose, quaternion_from_yaw
from afford.scene import ObjectState

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Region:
    """An axis-aligned rectangle on a surface at height z (the floor, or a table's top)."""

    name: str
    center: tuple[float, float]
    half_size: tuple[float, float]
    z: float = 0.0

    def contains_point(self, xy, *, tol: float = 1e-9) -> bool:
        """Whether the point's (x, y) lies in the rectangle (boundary included)."""
        dx = abs(float(xy[0]) - self.center[0])
        dy = abs(float(xy[1]) - self.center[1])
        return dx <= self.half_size[0] + tol and dy <= self.half_size[1] + tol

    def contains_footprint(
        self, pose: Pose, half_extents: HalfExtents, *, tol: float = 1e-9
    ) -> bool:
        """Whether the box's whole floor footprint lies in the rectangle."""
        poly = footprint(pose, half_extents)
        d = np.abs(poly - np.asarray(self.center, dtype=float))
        return bool(np.all(d <= np.asarray(self.half_size, dtype=float) + tol))


def sample_placement(
    region: Region,
    half_extents: HalfExtents,
    obstacles: Sequence[ObjectState],
    *,
    rng: np.random.Generator,
    max_tries: int = 50,
    margin: float = 0.01,
) -> Pose | None:
    """An upright pose resting on the region's surface (centre z = region.z + half height), with a
    uniformly random yaw, its footprint inside the region, and no 3-D overlap with any obstacle
    (both boxes inflated by `margin`). None after `max_tries` failed draws.

    The surface the region lies on may be among the obstacles: contact with what lies just below
    the box's bottom (within 2 * margin) is not counted as overlap.
    """
    hx, hy, hz = (float(v) for v in half_extents)
    cx, cy = (float(v) for v in region.center)
    rx, ry = (float(v) for v in region.half_size)
    z = float(region.z) + hz
    lift = 2.0 * margin + 1e-3  # the overlap test sees the box raised clear of its support
    for _ in range(max_tries):
        yaw = float(rng.uniform(-math.pi, math.pi))
        c, s = abs(math.cos(yaw)), abs(math.sin(yaw))
        ex, ey = c * hx + s * hy, s * hx + c * hy  # half sizes of the rotated footprint
        if ex > rx or ey > ry:
            continue
        x = cx + float(rng.uniform(-(rx - ex), rx - ex))
        y = cy + float(rng.uniform(-(ry - ey), ry - ey))
        pose = Pose((x, y, z), quaternion_from_yaw(yaw))
        if not region.contains_footprint(pose, half_extents, tol=1e-7):
            continue
        test = Pose((x, y, z + lift), pose.orientation)
        if any(
            boxes_overlap(test, half_extents, o.pose, o.half_extents, margin=margin)
            for o in obstacles
        ):
            continue
        return pose
    return None


def support_pose(
    goal: Pose,
    target_half_extents: HalfExtents,
    support_half_extents: HalfExtents,
    *,
    floor_z: float = 0.0,
) -> Pose:
    """The upright pose of a support box directly under `goal` (same x, y and yaw) whose top is
    where the target's bottom will be: support centre z = goal.z - target_half_z - support_half_z
    for an upright target (for a tilted one, its lowest point replaces goal.z - target_half_z).

    `floor_z` is only checked: a support that would reach below it (too tall for this goal) or
    float above it is logged at debug level; callers that need the support to stand on the floor
    check `support_bottom_gap(...) == 0` (within their tolerance).
    """
    target_bottom, _ = z_interval(goal, target_half_extents)
    shz = float(support_half_extents[2])
    z = target_bottom - shz
    gap = z - shz - floor_z
    if abs(gap) > 1e-6:
        log.debug("support bottom %.3f m %s the floor", abs(gap), "above" if gap > 0 else "below")
    return Pose((float(goal.x), float(goal.y), float(z)), quaternion_from_yaw(goal.yaw))


def support_bottom_gap(
    goal: Pose,
    target_half_extents: HalfExtents,
    support_half_extents: HalfExtents,
    *,
    floor_z: float = 0.0,
) -> float:
    """Height of the support's bottom above `floor_z` when it holds the target at `goal`
    (0 when it stands on the floor; negative when it is too tall for that goal)."""
    target_bottom, _ = z_interval(goal, target_half_extents)
    return float(target_bottom - 2.0 * float(support_half_extents[2]) - floor_z)


def is_supported_by(
    target_pose: Pose,
    target_half: HalfExtents,
    support_pose: Pose,
    support_half: HalfExtents,
    *,
    tol: float = 0.01,
) -> bool:
    """Whether the target rests on the support: the target's lowest point is within `tol` of the
    support's highest point, and the target's centre lies over the support's footprint."""
    target_bottom, _ = z_interval(target_pose, target_half)
    _, support_top = z_interval(support_pose, support_half)
    if abs(target_bottom - support_top) > tol:
        return False
    poly = footprint(support_pose, support_half)
    return point_in_polygon(target_pose.position[:2], poly)
