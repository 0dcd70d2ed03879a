"""Collision tests for the agent's disc (its floor footprint) and for boxes.

The agent is a tall vertical cylinder: it collides with anything whose floor footprint its disc
overlaps (objects, furniture, walls), whatever the object's height. Touching (distance exactly
equal to the radius) is not a collision.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from afford.geometry.boxes import HalfExtents, bounding_radius, boxes_overlap, footprint
from afford.geometry.poses import AgentPose, Pose
from afford.scene import ObjectState


def _segment_distances_sq(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Squared distance of each point (n, 2) to each edge of a closed polygon (k, 2): (n, k)."""
    a = polygon
    b = np.concatenate([polygon[1:], polygon[:1]])
    ab = b - a  # (k, 2)
    len_sq = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300)
    ap = points[:, None, :] - a[None, :, :]  # (n, k, 2)
    t = np.clip(np.einsum("nkj,kj->nk", ap, ab) / len_sq, 0.0, 1.0)
    d = ap - t[..., None] * ab
    return np.einsum("nkj,nkj->nk", d, d)


def _points_in_polygon(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Even-odd point-in-polygon test for any simple polygon, vectorised over points (n, 2)."""
    x, y = points[:, 0:1], points[:, 1:2]
    ax, ay = polygon[:, 0], polygon[:, 1]
    bx, by = np.concatenate([ax[1:], ax[:1]]), np.concatenate([ay[1:], ay[:1]])
    straddles = (ay > y) != (by > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_cross = ax + (y - ay) * (bx - ax) / (by - ay)
    crossings = straddles & (x < x_cross)
    return (np.count_nonzero(crossings, axis=1) % 2) == 1


def point_in_polygon(xy, polygon: np.ndarray) -> bool:
    """Whether the point lies strictly inside the simple polygon (even-odd rule)."""
    pt = np.asarray(xy, dtype=float)[None, :2]
    return bool(_points_in_polygon(pt, np.asarray(polygon, dtype=float).reshape(-1, 2))[0])


def discs_hit_polygon(centers: np.ndarray, radius: float, polygon: np.ndarray) -> np.ndarray:
    """Vectorised `disc_hits_polygon`: one bool per centre (n, 2)."""
    pts = np.asarray(centers, dtype=float).reshape(-1, 2)
    poly = np.asarray(polygon, dtype=float).reshape(-1, 2)
    if len(pts) == 0 or len(poly) == 0:
        return np.zeros(len(pts), dtype=bool)
    if len(poly) == 1:
        diff = pts - poly[0]
        return np.einsum("ij,ij->i", diff, diff) < radius * radius
    near = _segment_distances_sq(pts, poly).min(axis=1) < radius * radius
    if len(poly) >= 3:
        near |= _points_in_polygon(pts, poly)
    return near


def disc_hits_polygon(center_xy, radius: float, polygon: np.ndarray) -> bool:
    """Whether the open disc overlaps the polygon: its centre is inside, or an edge is nearer than
    `radius`. Exact for any simple polygon (either orientation)."""
    return bool(discs_hit_polygon(np.asarray(center_xy, dtype=float)[None, :2], radius, polygon)[0])


def discs_hit_walls(centers: np.ndarray, radius: float, room_size: float) -> np.ndarray:
    """Whether each disc crosses the room's walls (at +-room_size / 2)."""
    limit = 0.5 * room_size - radius
    pts = np.asarray(centers, dtype=float).reshape(-1, 2)
    return np.any(np.abs(pts) > limit, axis=1)


def _obstacle_footprint(obstacle: ObjectState) -> np.ndarray:
    return footprint(obstacle.pose, obstacle.half_extents)


def discs_hit_obstacles(
    centers: np.ndarray,
    obstacles: Iterable[ObjectState],
    *,
    radius: float,
    room_size: float | None = None,
) -> np.ndarray:
    """For each disc centre (n, 2), whether the disc overlaps any obstacle's footprint (or a wall
    when `room_size` is given). Cheap bounding-circle rejects come before the exact tests."""
    pts = np.asarray(centers, dtype=float).reshape(-1, 2)
    hit = np.zeros(len(pts), dtype=bool)
    if room_size is not None:
        hit |= discs_hit_walls(pts, radius, room_size)
    if len(pts) == 1:
        return _disc_hits_obstacles(pts, hit, obstacles, radius)
    for obstacle in obstacles:
        reach = bounding_radius(obstacle.half_extents) + radius
        diff = pts - np.asarray(obstacle.pose.position[:2])
        candidates = ~hit & (np.einsum("ij,ij->i", diff, diff) < reach * reach)
        if candidates.any():
            idx = np.flatnonzero(candidates)
            hit[idx] = discs_hit_polygon(pts[idx], radius, _obstacle_footprint(obstacle))
    return hit


_REJECT_SLACK = 1e-9  # m: the plain-float rejects below are this much more cautious than numpy's


def _disc_hits_obstacles(pts: np.ndarray, hit: np.ndarray, obstacles, radius: float) -> np.ndarray:
    """`discs_hit_obstacles` for one disc: the bounding-circle reject in plain floats (numpy's
    per-call cost dominated the agent's configuration tests), with a slack so that it rejects
    only what numpy's test rejects; the rest goes through the same exact test."""
    x, y = float(pts[0, 0]), float(pts[0, 1])
    for obstacle in obstacles:
        if hit[0]:
            break
        reach = bounding_radius(obstacle.half_extents) + radius
        position = obstacle.pose.position
        dx, dy = x - float(position[0]), y - float(position[1])
        if dx * dx + dy * dy >= (reach + _REJECT_SLACK) ** 2:
            continue
        diff = pts - np.asarray(position[:2])
        if np.einsum("ij,ij->i", diff, diff)[0] < reach * reach:
            hit[0] = discs_hit_polygon(pts, radius, _obstacle_footprint(obstacle))[0]
    return hit


def _path_misses_circle(path: Sequence[AgentPose], cx: float, cy: float, reach: float) -> bool:
    """Whether every segment of the path certainly stays `reach` (plus the slack) away from the
    centre, in plain floats (the same clamped projection as `_segments_near_circle`)."""
    limit = (reach + _REJECT_SLACK) ** 2
    for a, b in zip(path[:-1], path[1:], strict=True):
        ax, ay = a.x, a.y
        abx, aby = b.x - ax, b.y - ay
        len_sq = max(abx * abx + aby * aby, 1e-300)
        t = min(max(((cx - ax) * abx + (cy - ay) * aby) / len_sq, 0.0), 1.0)
        dx, dy = ax + t * abx - cx, ay + t * aby - cy
        if dx * dx + dy * dy < limit:
            return False
    return True


def agent_collides(
    q: AgentPose,
    obstacles: Iterable[ObjectState],
    *,
    radius: float,
    room_size: float | None = None,
) -> bool:
    """Whether the agent's disc at `q` overlaps any obstacle's footprint, or a wall when
    `room_size` is given. `discs_hit_obstacles` for one disc, its wall test in plain floats (the
    same comparisons) and no array built unless an obstacle passes the bounding-circle reject."""
    x, y = float(q.x), float(q.y)
    if room_size is not None:
        limit = 0.5 * room_size - radius
        if abs(x) > limit or abs(y) > limit:
            return True
    pts = None
    for obstacle in obstacles:
        reach = bounding_radius(obstacle.half_extents) + radius
        position = obstacle.pose.position
        dx, dy = x - float(position[0]), y - float(position[1])
        if dx * dx + dy * dy >= (reach + _REJECT_SLACK) ** 2:
            continue
        if pts is None:
            pts = np.array([[x, y]])
        if bool(_disc_hits_obstacles(pts, np.zeros(1, dtype=bool), (obstacle,), radius)[0]):
            return True
    return False


def interpolate_path(path: Sequence[AgentPose], step: float = 0.05) -> np.ndarray:
    """The path's waypoints and points in between, no more than `step` apart: (n, 2)."""
    xy = np.array([[q.x, q.y] for q in path], dtype=float).reshape(-1, 2)
    return _densify(xy, step)


def _densify(xy: np.ndarray, step: float) -> np.ndarray:
    if len(xy) <= 1:
        return xy
    seg = np.diff(xy, axis=0)
    lengths = np.hypot(seg[:, 0], seg[:, 1])
    counts = np.maximum(np.ceil(lengths / step - 1e-9).astype(int), 1)
    seg_index = np.repeat(np.arange(len(seg)), counts)
    offsets = np.arange(counts.sum()) - np.repeat(np.cumsum(counts) - counts, counts)
    frac = offsets / np.repeat(counts, counts)
    pts = xy[seg_index] + frac[:, None] * seg[seg_index]
    return np.vstack([pts, xy[-1:]])


def _segments_near_circle(xy: np.ndarray, center: np.ndarray, reach: float) -> np.ndarray:
    """For each segment of the polyline xy (n, 2), whether it passes within `reach` of `center`."""
    a, b = xy[:-1], xy[1:]
    ab = b - a
    len_sq = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300)
    t = np.clip(np.einsum("ij,ij->i", center - a, ab) / len_sq, 0.0, 1.0)
    d = a + t[:, None] * ab - center
    return np.einsum("ij,ij->i", d, d) < reach * reach


def path_collides(
    path: Sequence[AgentPose],
    obstacle: ObjectState,
    *,
    radius: float,
    step: float = 0.05,
) -> bool:
    """Whether the agent, moving along the polyline `path`, hits `obstacle` at any waypoint or at
    any interpolated point (points no more than `step` apart, as the simulator checks them).

    Segments whose distance to the obstacle's bounding circle exceeds the radius are rejected
    before any point is interpolated; only the segments that pass near are checked exactly.
    """
    if len(path) == 0:
        return False
    reach = bounding_radius(obstacle.half_extents) + radius
    if len(path) == 1:
        return agent_collides(path[0], (obstacle,), radius=radius)
    position = obstacle.pose.position
    if _path_misses_circle(path, float(position[0]), float(position[1]), reach):
        return False  # most (object, path) pairs: no array built
    xy = np.array([[q.x, q.y] for q in path], dtype=float).reshape(-1, 2)
    center = np.asarray(position[:2], dtype=float)
    near = _segments_near_circle(xy, center, reach)
    if not near.any():
        return False
    poly = _obstacle_footprint(obstacle)
    for i in np.flatnonzero(near):
        pts = _densify(xy[i : i + 2], step)
        diff = pts - center
        close = np.einsum("ij,ij->i", diff, diff) < reach * reach
        if close.any() and discs_hit_polygon(pts[close], radius, poly).any():
            return True
    return False


def path_collides_any(
    path: Sequence[AgentPose],
    obstacles: Iterable[ObjectState],
    *,
    radius: float,
    room_size: float | None = None,
    step: float = 0.05,
) -> bool:
    """Whether the path hits any of the obstacles (or a wall when `room_size` is given)."""
    pts = interpolate_path(path, step)
    return bool(discs_hit_obstacles(pts, obstacles, radius=radius, room_size=room_size).any())


def object_collides(
    pose: Pose,
    half_extents: HalfExtents,
    obstacles: Iterable[ObjectState],
    *,
    margin: float = 0.0,
) -> bool:
    """Whether a box at `pose` overlaps any obstacle's box in 3-D (both inflated by `margin`)."""
    return any(
        boxes_overlap(pose, half_extents, o.pose, o.half_extents, margin=margin) for o in obstacles
    )
