"""The empty room learning happens in: one object, the agent, nothing else."""

from __future__ import annotations

from afford.config import Catalogue, WorldConfig
from afford.geometry.poses import AgentPose, Pose
from afford.scene import ObjectSpec, SceneSpec

OBJECT = "object"
WALL_MARGIN = 2.5  # m from a wall the object (pickup) or agent (drop) keeps in collection


def empty_room(catalogue: Catalogue, object_type: str, world: WorldConfig) -> SceneSpec:
    """The object alone on the floor of an empty room, the agent in a corner."""
    if object_type not in catalogue.objects:
        raise KeyError(object_type)
    half_z = catalogue.objects[object_type].half_extents[2]
    corner = world.room_size / 2 - 0.5
    return SceneSpec(
        furniture=(),
        objects=(ObjectSpec(OBJECT, object_type, Pose.from_xyz_yaw(0.0, 0.0, half_z)),),
        agent=AgentPose(-corner, -corner, 0.0),
        room_size=world.room_size,
    )


def central_half_width(world: WorldConfig, margin: float) -> float:
    """Half width of the square, centred in the room, that stays `margin` from every wall (at
    least a quarter of the room's half width)."""
    half = world.room_size / 2
    return max(half - margin, half / 4)
