"""Poses: a 6-D object pose and the agent's planar pose, with planar frame changes."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]


def wrap_angle(angle):
    """Wrap an angle, or a numpy array of angles elementwise, to [-pi, pi)."""
    return (angle + math.pi) % (2.0 * math.pi) - math.pi


def yaw_from_quaternion(q: Quat) -> float:
    """Heading of a body's x axis about the world z axis (quaternion in pybullet's x, y, z, w order)."""
    x, y, z, w = q
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def quaternion_from_yaw(yaw: float) -> Quat:
    half = 0.5 * yaw
    return (0.0, 0.0, math.sin(half), math.cos(half))


def rotation_matrix(q: Quat) -> np.ndarray:
    """3x3 rotation matrix of a unit quaternion (x, y, z, w)."""
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


@dataclass(frozen=True)
class Pose:
    """An object pose: position of the body's centre and its orientation (x, y, z, w)."""

    position: Vec3
    orientation: Quat = (0.0, 0.0, 0.0, 1.0)

    @classmethod
    def from_xyz_yaw(cls, x: float, y: float, z: float, yaw: float = 0.0) -> Pose:
        return cls((float(x), float(y), float(z)), quaternion_from_yaw(yaw))

    @property
    def x(self) -> float:
        return self.position[0]

    @property
    def y(self) -> float:
        return self.position[1]

    @property
    def z(self) -> float:
        return self.position[2]

    @property
    def yaw(self) -> float:
        return yaw_from_quaternion(self.orientation)

    @property
    def xy(self) -> np.ndarray:
        return np.array(self.position[:2])

    def rotation(self) -> np.ndarray:
        return rotation_matrix(self.orientation)

    def upright_cosine(self) -> float:
        """Cosine between the body's z axis and the world's z axis (1 when upright)."""
        return float(self.rotation()[2, 2])

    def __repr__(self) -> str:
        x, y, z = self.position
        return f"Pose({x:.3f}, {y:.3f}, {z:.3f}, yaw={math.degrees(self.yaw):.0f}deg)"


@dataclass(frozen=True)
class AgentPose:
    """The agent's planar pose: position of its vertical axis and heading."""

    x: float
    y: float
    yaw: float = 0.0

    @property
    def xy(self) -> np.ndarray:
        return np.array((self.x, self.y))

    @property
    def heading(self) -> np.ndarray:
        return np.array((math.cos(self.yaw), math.sin(self.yaw)))

    def to_local(self, frame_xy: np.ndarray | tuple[float, float], frame_yaw: float) -> AgentPose:
        """Express this pose in the planar frame (frame_xy, frame_yaw)."""
        return planar_to_local(self, frame_xy, frame_yaw)

    def __repr__(self) -> str:
        return f"AgentPose({self.x:.3f}, {self.y:.3f}, yaw={math.degrees(self.yaw):.0f}deg)"


def planar_to_local(pose: AgentPose, frame_xy, frame_yaw: float) -> AgentPose:
    """World-frame planar pose -> the same pose expressed in a planar frame."""
    c, s = math.cos(frame_yaw), math.sin(frame_yaw)
    dx, dy = pose.x - float(frame_xy[0]), pose.y - float(frame_xy[1])
    return AgentPose(c * dx + s * dy, -s * dx + c * dy, wrap_angle(pose.yaw - frame_yaw))


def planar_to_world(local: AgentPose, frame_xy, frame_yaw: float) -> AgentPose:
    """Planar pose expressed in a frame -> the same pose in the world frame."""
    c, s = math.cos(frame_yaw), math.sin(frame_yaw)
    return AgentPose(
        float(frame_xy[0]) + c * local.x - s * local.y,
        float(frame_xy[1]) + s * local.x + c * local.y,
        wrap_angle(local.yaw + frame_yaw),
    )
