"""The empty room learning happens in: one object, the agent, nothing else."""

from __future__ import annotations

from afford.config import Catalogue, WorldConfig
from afford.geometry.poses import AgentPose, Pose
from afford.scene import FurnitureSpec, ObjectSpec, SceneSpec

OBJECT = "object"  # the name of the room's one subject: an object, or a cabinet (open/close)
WALL_MARGIN = 2.5  # m from a wall the object (pickup) or agent (drop) keeps in collection


def subject_kind(catalogue: Catalogue, type_name: str):
    """The catalogue entry of a learning room's subject: an object type or a cabinet type."""
    if type_name in catalogue.objects:
        return catalogue.objects[type_name]
    if type_name in catalogue.cabinets:
        return catalogue.cabinets[type_name]
    raise KeyError(type_name)


def empty_room(catalogue: Catalogue, object_type: str, world: WorldConfig) -> SceneSpec:
    """The object alone on the floor of an empty room, the agent in a corner. A cabinet type
    (open/close) stands alone at the room's centre, its front facing +x, named OBJECT."""
    if object_type in catalogue.cabinets:
        corner = world.room_size / 2 - 0.5
        half_z = catalogue.cabinets[object_type].size[2] / 2
        return SceneSpec(
            furniture=(FurnitureSpec(OBJECT, object_type, Pose.from_xyz_yaw(0.0, 0.0, half_z)),),
            objects=(),
            agent=AgentPose(-corner, -corner, 0.0),
            room_size=world.room_size,
        )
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
