"""Pure geometry shared by the world, the streams and the samplers (no pybullet).

Submodules: `poses` (Pose, AgentPose, planar frames), `agent` (hand kinematics), `boxes` (oriented
boxes), `collision` (agent disc and box tests), `motion` (occupancy-grid paths), `placement`
(regions, placements, supports). Only the pose types are re-exported here, so that importing a
pose does not import everything that depends on `afford.scene`.
"""

from afford.geometry.poses import AgentPose, Pose, wrap_angle, yaw_from_quaternion

__all__ = ["AgentPose", "Pose", "wrap_angle", "yaw_from_quaternion"]
