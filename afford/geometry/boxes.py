"""Oriented boxes: corners, floor footprints, height intervals and an exact 3-D overlap test.

A box is given as a `Pose` (centre and orientation) and its half extents along the body's axes,
as `ObjectState` perceives it. Cylinders are treated as their bounding box.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import lru_cache

import numpy as np

from afford.geometry.poses import Pose

HalfExtents = Sequence[float]

_SIGNS = np.array([[sx, sy, sz] for sx in (-1.0, 1.0) for sy in (-1.0, 1.0) for sz in (-1.0, 1.0)])
_EPS = 1e-9


def _half(half_extents: HalfExtents) -> tuple[float, float, float]:
    hx, hy, hz = (float(v) for v in half_extents)
    return hx, hy, hz


@lru_cache(maxsize=4096)
def _rotation(orientation: tuple[float, float, float, float]) -> np.ndarray:
    rot = Pose((0.0, 0.0, 0.0), orientation).rotation()
    rot.setflags(write=False)
    return rot


def rotation(pose: Pose) -> np.ndarray:
    """The pose's 3x3 rotation matrix (cached, read-only)."""
    return _rotation(tuple(float(v) for v in pose.orientation))


def corners(pose: Pose, half_extents: HalfExtents) -> np.ndarray:
    """The box's 8 corners in the world frame, shape (8, 3)."""
    local = _SIGNS * np.asarray(_half(half_extents))
    return local @ rotation(pose).T + np.asarray(pose.position, dtype=float)


def convex_hull_2d(points: np.ndarray) -> np.ndarray:
    """Convex hull of 2-D points, counter-clockwise, without repeated or collinear vertices."""
    pts = np.unique(np.round(np.asarray(points, dtype=float), 12), axis=0)  # sorted by x, then y
    if len(pts) <= 2:
        return pts

    def cross(o: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[np.ndarray] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= _EPS:
            lower.pop()
        lower.append(p)
    upper: list[np.ndarray] = []
    for p in pts[::-1]:
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= _EPS:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


@lru_cache(maxsize=8192)
def _footprint(
    position: tuple[float, float, float],
    orientation: tuple[float, float, float, float],
    half: tuple[float, float, float],
) -> np.ndarray:
    rot = _rotation(orientation)
    if abs(abs(rot[2, 2]) - 1.0) < 1e-9:  # upright (or upside down): the top face is the footprint
        local = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]) * half[:2]
        poly = local @ rot[:2, :2].T + np.asarray(position[:2])
        if rot[2, 2] < 0.0:  # mirrored in the plane: restore counter-clockwise order
            poly = poly[::-1]
    else:
        pts = (_SIGNS * np.asarray(half)) @ rot.T + np.asarray(position)
        poly = convex_hull_2d(pts[:, :2])
    poly.setflags(write=False)
    return poly


def footprint(pose: Pose, half_extents: HalfExtents) -> np.ndarray:
    """The box projected on the floor: a convex polygon, counter-clockwise, shape (k, 2), k in 4..6.

    The array is cached and read-only; copy it before changing it.
    """
    return _footprint(
        tuple(float(v) for v in pose.position),
        tuple(float(v) for v in pose.orientation),
        _half(half_extents),
    )


def z_interval(pose: Pose, half_extents: HalfExtents) -> tuple[float, float]:
    """Lowest and highest z the box reaches."""
    reach = float(np.abs(rotation(pose)[2]) @ np.asarray(_half(half_extents)))
    return pose.z - reach, pose.z + reach


def bounding_radius(half_extents: HalfExtents) -> float:
    """Radius of the sphere about the centre that contains the box (it also bounds the footprint)."""
    return _bounding_radius(tuple(half_extents))


@lru_cache(maxsize=4096)
def _bounding_radius(half: tuple[float, float, float]) -> float:
    # cached: the collision tests' bounding-circle rejects ask for it once per obstacle and test
    return float(np.linalg.norm(half))


_SPHERE_SLACK = 1e-9  # relative: _spheres_apart rejects only pairs this far beyond numpy's test


def _spheres_apart(pa, half_a: tuple, pb, half_b: tuple, margin: float) -> bool:
    """Whether the boxes' bounding spheres are certainly apart, in plain floats: only pairs that
    `boxes_overlap`'s numpy sphere test rejects too (the slack is far above the few units of
    rounding by which the two computations can differ), so the answer is unchanged."""
    dx, dy, dz = (float(pb[0]) - float(pa[0]), float(pb[1]) - float(pa[1]),
                  float(pb[2]) - float(pa[2]))  # fmt: skip
    ra = math.sqrt(sum((h + margin) ** 2 for h in half_a))
    rb = math.sqrt(sum((h + margin) ** 2 for h in half_b))
    return dx * dx + dy * dy + dz * dz > (ra + rb) ** 2 * (1.0 + _SPHERE_SLACK) + _SPHERE_SLACK


def boxes_overlap(
    pose_a: Pose,
    half_a: HalfExtents,
    pose_b: Pose,
    half_b: HalfExtents,
    *,
    margin: float = 0.0,
) -> bool:
    """Whether two oriented boxes overlap: the exact separating-axis test on 15 axes.

    `margin` inflates both boxes' half extents (so boxes closer than 2 * margin overlap). Boxes
    that only touch (a gap of exactly zero) do not overlap.
    """
    half_a, half_b = _half(half_a), _half(half_b)
    if _spheres_apart(pose_a.position, half_a, pose_b.position, half_b, margin):
        return False  # most pairs (the planner's pose-pose tests): no array built
    ha = np.asarray(half_a) + margin
    hb = np.asarray(half_b) + margin
    t_world = np.asarray(pose_b.position, dtype=float) - np.asarray(pose_a.position, dtype=float)
    if float(t_world @ t_world) >= (np.linalg.norm(ha) + np.linalg.norm(hb)) ** 2:
        return False  # bounding spheres apart
    ra_mat, rb_mat = rotation(pose_a), rotation(pose_b)
    rot = ra_mat.T @ rb_mat  # B's axes in A's frame
    t = ra_mat.T @ t_world  # B's centre in A's frame
    abs_rot = np.abs(rot) + 1e-12  # guards the cross-product axes of parallel edges
    tol = 1e-12
    # A's face axes.
    if np.any(np.abs(t) >= ha + abs_rot @ hb - tol):
        return False
    # B's face axes.
    if np.any(np.abs(t @ rot) >= abs_rot.T @ ha + hb - tol):
        return False
    # Edge-edge axes A_i x B_j.
    for i in range(3):
        i1, i2 = (i + 1) % 3, (i + 2) % 3
        for j in range(3):
            j1, j2 = (j + 1) % 3, (j + 2) % 3
            ra = ha[i1] * abs_rot[i2, j] + ha[i2] * abs_rot[i1, j]
            rb = hb[j1] * abs_rot[i, j2] + hb[j2] * abs_rot[i, j1]
            dist = abs(t[i2] * rot[i1, j] - t[i1] * rot[i2, j])
            if dist >= ra + rb - tol:
                # A degenerate axis (parallel edges) has ra + rb ~ 0 and dist ~ 0: not separating.
                if ra + rb > 1e-9:
                    return False
    return True
