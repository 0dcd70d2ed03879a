"""Building the world's bodies from primitives: floor, walls, furniture, movable objects, agent.

Every body is made with createCollisionShape + createVisualShape + createMultiBody on the World's
own client: boxes and cylinders from primitives, mesh objects from OBJ files inside the pybullet
wheel (afford.sim.meshes), shifted so that the body's link frame is the mesh's bounding-box centre,
with the mesh's own centre of mass (`Body.com`) and inertia.

A mesh type whose catalogue entry says ``collision: sphere`` (the soccer ball) collides as a sphere
of its bounding box's mean radius, centred on the box centre, and is drawn with its mesh. For a
ball that is the exact shape, not an approximation: the 4526-vertex hull pybullet builds from the
ball's mesh is itself a faceted sphere (extents 22.02-22.16 cm), and a bouncing ball (restitution
0.8) spends about 1000 steps against it, at ~115 us a step against the hull; a sphere contact is
analytic. Mass and inertia stay the mesh's; the centre of mass is the centre (the mesh's is 2e-9 m
from it). It must be given no inertial frame offset: pybullet then wraps the sphere in a compound
shape of zero collision margin, on which a restitution-0.8 ball never stops micro-bouncing
(measured: 2000 steps, still 0.18 m/s; with the plain sphere it rests after ~650).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np

from afford.config import FurnitureType, ObjectType, WorldConfig
from afford.geometry.poses import Pose, Vec3
from afford.sim.meshes import MeshGeometry, data_path, mesh_geometry
from afford.sim.quiet import pybullet as p

FLOOR_THICKNESS = 0.1
WALL_THICKNESS = 0.1
FLOOR_COLOR = (0.82, 0.82, 0.78, 1.0)
WALL_COLOR = (0.92, 0.9, 0.85, 1.0)
AGENT_COLOR = (0.25, 0.3, 0.35, 1.0)
HAND_COLOR = (1.0, 0.85, 0.1, 1.0)
# Bullet multiplies the friction and the restitution of the two bodies in contact. Static bodies
# get 1.0 for both, so an object's catalogue values are what it shows against the floor.
STATIC_FRICTION = 1.0
STATIC_RESTITUTION = 1.0
ROUND_FRICTION = 0.002  # rolling and spinning friction of cylinders, or they never settle
MESH_FRICTION = 0.001  # default rolling/spinning friction of meshes (a catalogue entry may set its own)
AGENT_GROUP = 0x40  # the agent's collision filter group (pybullet uses 1 for dynamic, 2 for static)
RAY_MASK = 0xFFFF & ~AGENT_GROUP  # rays from the agent's eye ignore the agent


class BodyKind(Enum):
    FLOOR = "floor"
    WALL = "wall"
    FURNITURE = "furniture"
    OBJECT = "object"
    AGENT = "agent"


@dataclass(frozen=True)
class Body:
    """One body of the world and what the World needs to know about it."""

    name: str
    type: str
    kind: BodyKind
    body_id: int
    shape_id: int  # its collision shape, reused for queries at hypothetical poses
    half_extents: Vec3
    shape: str = "box"
    grip: Vec3 = (0.0, 0.0, 0.0)
    pickupable: bool = False
    com: Vec3 = (0.0, 0.0, 0.0)  # centre of mass in the body's frame (box centre); meshes only

    @property
    def movable(self) -> bool:
        return self.kind is BodyKind.OBJECT


# Shapes made on each client, by what they are made of. A shape is immutable once made, so bodies
# (of one World, or of the Worlds a reused client builds one after another) share it: a mesh's
# collision shape costs 1-125 ms to load, a body made from an existing shape well under 1 ms.
_SHAPES: dict[int, dict[tuple, object]] = {}


def forget_shapes(client: int) -> None:
    """Drop the shapes recorded for `client` (a new connection, or one whose simulation was reset)."""
    _SHAPES.pop(client, None)


def _shared(client: int, key: tuple, make):
    shapes = _SHAPES.setdefault(client, {})
    if key not in shapes:
        shapes[key] = make()
    return shapes[key]


def box_shapes(client: int, half_extents: Vec3, color) -> tuple[int, int]:
    def make() -> tuple[int, int]:
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half_extents, physicsClientId=client)
        vis = p.createVisualShape(
            p.GEOM_BOX, halfExtents=half_extents, rgbaColor=color, physicsClientId=client
        )
        return col, vis

    return _shared(client, ("box", tuple(map(float, half_extents)), tuple(map(float, color))), make)


def cylinder_shapes(client: int, radius: float, height: float, color) -> tuple[int, int]:
    def make() -> tuple[int, int]:
        col = p.createCollisionShape(
            p.GEOM_CYLINDER, radius=radius, height=height, physicsClientId=client
        )
        vis = p.createVisualShape(
            p.GEOM_CYLINDER, radius=radius, length=height, rgbaColor=color, physicsClientId=client
        )
        return col, vis

    return _shared(client, ("cylinder", float(radius), float(height), tuple(map(float, color))), make)


def _static(client: int, body: int) -> None:
    p.changeDynamics(
        body,
        -1,
        lateralFriction=STATIC_FRICTION,
        restitution=STATIC_RESTITUTION,
        physicsClientId=client,
    )


def build_room(client: int, room_size: float, wall_height: float) -> list[Body]:
    """A floor whose top is z = 0 and four walls around the square [-s/2, s/2]^2."""
    half = room_size / 2
    bodies = []
    floor_half = (half + WALL_THICKNESS, half + WALL_THICKNESS, FLOOR_THICKNESS / 2)
    col, vis = box_shapes(client, floor_half, FLOOR_COLOR)
    fid = p.createMultiBody(0, col, vis, (0, 0, -FLOOR_THICKNESS / 2), physicsClientId=client)
    _static(client, fid)
    bodies.append(Body("floor", "floor", BodyKind.FLOOR, fid, col, floor_half))
    t = WALL_THICKNESS / 2
    long_half = (half + WALL_THICKNESS, t, wall_height / 2)
    short_half = (t, half + WALL_THICKNESS, wall_height / 2)
    walls = [
        ("wall_north", long_half, (0.0, half + t)),
        ("wall_south", long_half, (0.0, -half - t)),
        ("wall_east", short_half, (half + t, 0.0)),
        ("wall_west", short_half, (-half - t, 0.0)),
    ]
    for name, he, (x, y) in walls:
        col, vis = box_shapes(client, he, WALL_COLOR)
        wid = p.createMultiBody(0, col, vis, (x, y, wall_height / 2), physicsClientId=client)
        _static(client, wid)
        bodies.append(Body(name, "wall", BodyKind.WALL, wid, col, he))
    return bodies


def build_furniture(client: int, name: str, type_name: str, kind: FurnitureType, pose: Pose) -> Body:
    he = tuple(float(s) / 2 for s in kind.size)
    col, vis = box_shapes(client, he, kind.color)
    bid = p.createMultiBody(0, col, vis, pose.position, pose.orientation, physicsClientId=client)
    _static(client, bid)
    return Body(name, type_name, BodyKind.FURNITURE, bid, col, he)


def build_object(
    client: int, name: str, type_name: str, kind: ObjectType, pose: Pose, shape_id: int, visual_id: int
) -> Body:
    """A movable object with its catalogue mass, friction and restitution; sleeping enabled.
    A mesh gets its own centre of mass and (diagonal) inertia; `pose` is its box centre's."""
    com = (0.0, 0.0, 0.0)
    extra: dict = {}
    inertial: dict = {}
    if kind.shape == "mesh":
        geo = mesh_geometry_of(kind)
        if kind.collision != "sphere":  # a ball's centre of mass is its centre (the mesh's: 2e-9 m off)
            com = geo.com
            inertial = {"baseInertialFramePosition": com}
        extra["localInertiaDiagonal"] = [float(kind.mass * v) for v in np.diag(geo.inertia)]
    bid = p.createMultiBody(
        kind.mass, shape_id, visual_id, pose.position, pose.orientation, physicsClientId=client,
        **inertial,
    )
    default_round = {"cylinder": ROUND_FRICTION, "mesh": MESH_FRICTION}.get(kind.shape)
    rolling = kind.rolling_friction if kind.rolling_friction is not None else default_round
    spinning = kind.spinning_friction if kind.spinning_friction is not None else default_round
    if rolling is not None:
        extra["rollingFriction"] = rolling
    if spinning is not None:
        extra["spinningFriction"] = spinning
    p.changeDynamics(
        bid,
        -1,
        lateralFriction=kind.friction,
        restitution=kind.restitution,
        activationState=p.ACTIVATION_STATE_ENABLE_SLEEPING,
        physicsClientId=client,
        **extra,
    )
    return Body(
        name, type_name, BodyKind.OBJECT, bid, shape_id, kind.half_extents, kind.shape,
        kind.grip, kind.pickupable, com,
    )


def mesh_geometry_of(kind: ObjectType) -> MeshGeometry:
    return mesh_geometry(kind.mesh, tuple(kind.scale), tuple(kind.upright))


def sphere_radius(kind: ObjectType) -> float:
    """The collision sphere of a ``collision: sphere`` type: its bounding box's mean half extent."""
    return float(sum(kind.size)) / 6


def mesh_shapes(client: int, kind: ObjectType) -> tuple[int, int]:
    """Collision and visual shapes of a mesh type, framed so that the box centre is the origin."""
    key = ("mesh", kind.mesh, tuple(kind.scale), tuple(kind.upright), kind.visual_mesh, tuple(kind.color),
           kind.collision)
    return _shared(client, key, lambda: _load_mesh_shapes(client, kind))


def _load_mesh_shapes(client: int, kind: ObjectType) -> tuple[int, int]:
    geo = mesh_geometry_of(kind)
    frame = {"meshScale": list(geo.scale)}
    position = [-v for v in geo.offset]
    if kind.collision == "sphere":
        col = p.createCollisionShape(p.GEOM_SPHERE, radius=sphere_radius(kind), physicsClientId=client)
    else:
        col = p.createCollisionShape(
            p.GEOM_MESH, fileName=str(geo.path), collisionFramePosition=position,
            collisionFrameOrientation=geo.orientation, physicsClientId=client, **frame,
        )
    visual = data_path() / kind.visual_mesh if kind.visual_mesh else geo.path
    vis = p.createVisualShape(
        p.GEOM_MESH, fileName=str(visual), visualFramePosition=position,
        visualFrameOrientation=geo.orientation, rgbaColor=kind.color, physicsClientId=client, **frame,
    )
    if col < 0 or vis < 0:
        raise ValueError(f"pybullet could not load the mesh {kind.mesh!r}")
    return col, vis


def object_shapes(client: int, kind: ObjectType) -> tuple[int, int]:
    """Collision and visual shapes of an object type (shared by every body of that type)."""
    if kind.shape == "mesh":
        return mesh_shapes(client, kind)
    if kind.shape == "cylinder":
        return cylinder_shapes(client, kind.size[0] / 2, kind.size[2], kind.color)
    return box_shapes(client, kind.half_extents, kind.color)


def build_agent(client: int, config: WorldConfig) -> Body:
    """A static cylinder standing on the floor, with visual-only markers (no collision shape) for
    its heading (a nose at eye height) and its hand (a small sphere at the default hand height)."""
    r, h = config.agent_radius, config.agent_height
    col, vis = cylinder_shapes(client, r, h, AGENT_COLOR)
    nose = _shared(client, ("agent nose",), lambda: p.createVisualShape(
        p.GEOM_BOX, halfExtents=(0.06, 0.03, 0.03), rgbaColor=HAND_COLOR, physicsClientId=client
    ))
    hand = _shared(client, ("agent hand",), lambda: p.createVisualShape(
        p.GEOM_SPHERE, radius=0.03, rgbaColor=HAND_COLOR, physicsClientId=client
    ))
    nose_z = min(config.eye_height, h) - h / 2 - 0.08
    links = [(nose, (r, 0.0, nose_z)), (hand, (config.hand_reach, 0.0, config.default_hand_height - h / 2))]
    bid = p.createMultiBody(
        0,
        col,
        vis,
        (0.0, 0.0, h / 2),
        linkMasses=[0.0] * len(links),
        linkCollisionShapeIndices=[-1] * len(links),
        linkVisualShapeIndices=[v for v, _ in links],
        linkPositions=[pos for _, pos in links],
        linkOrientations=[(0, 0, 0, 1)] * len(links),
        linkInertialFramePositions=[(0, 0, 0)] * len(links),
        linkInertialFrameOrientations=[(0, 0, 0, 1)] * len(links),
        linkParentIndices=[0] * len(links),
        linkJointTypes=[p.JOINT_FIXED] * len(links),
        linkJointAxis=[(0, 0, 0)] * len(links),
        physicsClientId=client,
    )
    # Its own collision group, so the eye's rays (mask RAY_MASK) pass through its body.
    p.setCollisionFilterGroupMask(bid, -1, AGENT_GROUP, -1, physicsClientId=client)
    return Body("agent", "agent", BodyKind.AGENT, bid, col, (r, r, h / 2), "cylinder")


def aabb_of(half_extents: Vec3, pose: Pose) -> tuple[np.ndarray, np.ndarray]:
    """Axis-aligned bounds of a box (or a cylinder's bounding box) at a pose."""
    centre = np.asarray(pose.position, dtype=float)
    reach = np.abs(pose.rotation()) @ np.asarray(half_extents, dtype=float)
    return centre - reach, centre + reach
