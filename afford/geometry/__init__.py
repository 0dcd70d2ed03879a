"""Pure geometry shared by the world, the streams and the samplers (no pybullet)."""

from afford.geometry.boxes import boxes_overlap, corners, footprint, z_interval
from afford.geometry.collision import (
    agent_collides,
    disc_hits_polygon,
    object_collides,
    path_collides,
    path_collides_any,
)
from afford.geometry.motion import OccupancyGrid, occupancy_grid, plan_path
from afford.geometry.placement import (
    Region,
    is_supported_by,
    sample_placement,
    support_bottom_gap,
    support_pose,
)
from afford.geometry.poses import AgentPose, Pose, wrap_angle, yaw_from_quaternion

__all__ = [
    "AgentPose",
    "OccupancyGrid",
    "Pose",
    "Region",
    "agent_collides",
    "boxes_overlap",
    "corners",
    "disc_hits_polygon",
    "footprint",
    "is_supported_by",
    "object_collides",
    "occupancy_grid",
    "path_collides",
    "path_collides_any",
    "plan_path",
    "sample_placement",
    "support_bottom_gap",
    "support_pose",
    "wrap_angle",
    "yaw_from_quaternion",
    "z_interval",
]
