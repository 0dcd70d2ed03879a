"""Would a body's shape, put at some pose, overlap anything? Queried without moving any body.

Uses the broadphase (getOverlappingObjects on the pose's AABB) for candidates, then
getClosestPoints with the query shape at the pose. Unlike getContactPoints this also reports
static-static overlaps (the agent against furniture).
"""

from __future__ import annotations

from collections.abc import Collection, Iterable

from afford.geometry.poses import Pose, Vec3
from afford.sim.bodies import aabb_of
from afford.sim.quiet import pybullet as p

PENETRATION_TOLERANCE = 1e-3  # metres of overlap still counted as touching, not colliding
BROADPHASE_MARGIN = 0.01


def colliding_bodies(
    client: int,
    shape_id: int,
    half_extents: Vec3,
    pose: Pose,
    *,
    ignore: Collection[int] = (),
    candidates: Iterable[int] | None = None,
) -> list[int]:
    """Ids of the bodies (other than `ignore`) the shape would penetrate at `pose`, in id order."""
    if candidates is None:
        lo, hi = aabb_of(half_extents, pose)
        found = p.getOverlappingObjects(
            (lo - BROADPHASE_MARGIN).tolist(), (hi + BROADPHASE_MARGIN).tolist(),
            physicsClientId=client,
        )
        candidates = sorted({body for body, _ in found or ()})
    hits = []
    for body in candidates:
        if body in ignore:
            continue
        points = p.getClosestPoints(
            -1,
            body,
            0.0,
            collisionShapeA=shape_id,
            collisionShapePositionA=pose.position,
            collisionShapeOrientationA=pose.orientation,
            physicsClientId=client,
        )
        if any(pt[8] < -PENETRATION_TOLERANCE for pt in points):
            hits.append(body)
    return hits
