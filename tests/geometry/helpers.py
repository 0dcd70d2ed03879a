"""Small builders shared by the geometry tests."""

from __future__ import annotations

from afford.geometry.poses import Pose
from afford.scene import ObjectState


def box(
    name: str,
    x: float,
    y: float,
    hx: float,
    hy: float,
    hz: float = 0.4,
    yaw: float = 0.0,
    z: float | None = None,
) -> ObjectState:
    """A static box standing on the floor (or centred at z)."""
    pose = Pose.from_xyz_yaw(x, y, hz if z is None else z, yaw)
    return ObjectState(name, "box", pose, (hx, hy, hz), movable=False, pickupable=False)
