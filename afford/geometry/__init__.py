"""Pure geometry shared by the world, the streams and the samplers (no pybullet)."""

from afford.geometry.poses import AgentPose, Pose, wrap_angle, yaw_from_quaternion

__all__ = ["AgentPose", "Pose", "wrap_angle", "yaw_from_quaternion"]
