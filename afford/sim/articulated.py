"""Articulated furniture: a cabinet whose hinged door is a pybullet revolute joint.

A cabinet is one static multibody: the carcass (back, sides, top and bottom panels, open at the
front) as its base, and the door as its one link, turning about a vertical hinge at the front's -y
edge. The door is moved kinematically (resetJointState), as AI2-Thor sets `openness` directly.

AI2-Thor's semantics, kept here:
- OpenObject / CloseObject need the object (its handle, on the door's free edge) visible: within
  `visibility_range` of the agent's axis, inside the field of view, an unobstructed ray from the eye.
- The door must not hit the agent (or a movable object) as it swings: the action fails and the
  door stays where it was.
- Opening an open door, or closing a closed one, fails.
- Perception reports `openable` and `openness`; what lies inside a closed opaque cabinet is not
  perceived (AI2-Thor's visibility hides the contents of closed receptacles).

Cabinet frame: origin at the carcass's centre, x out of the front, z up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from afford.config import CabinetType, WorldConfig
from afford.geometry.poses import AgentPose, Pose, quaternion_from_yaw, wrap_angle
from afford.scene import ObjectState, Outcome
from afford.sim.bodies import RAY_MASK, Body, BodyKind
from afford.sim.quiet import pybullet as p

DOOR_LINK = 0
SWING_STEP = math.radians(5)  # the door's sweep is checked at most this far apart
HANDLE_INSET = 0.05  # m from the door's free edge to its handle
HANDLE_SIZE = (0.02, 0.02, 0.12)  # visual only
OPEN_TOLERANCE = 1e-3  # openness below this is closed


@dataclass(frozen=True)
class Cabinet:
    """The simulator's record of one cabinet: its body, catalogue type and pose."""

    name: str
    body_id: int
    kind: CabinetType
    pose: Pose

    @property
    def half_extents(self) -> tuple[float, float, float]:
        d, w, h = self.kind.size
        return (d / 2, w / 2, h / 2)

    def local(self, point) -> np.ndarray:
        """A world point in the cabinet's frame."""
        return self.pose.rotation().T @ (np.asarray(point, dtype=float) - np.asarray(self.pose.position))

    def world(self, point) -> np.ndarray:
        return np.asarray(self.pose.position) + self.pose.rotation() @ np.asarray(point, dtype=float)

    def contains(self, point) -> bool:
        """Is a world point inside the carcass's interior (between its panels)?"""
        x, y, z = self.local(point)
        hx, hy, hz = self.half_extents
        inner = self.kind.wall
        return abs(x) < hx and abs(y) < hy - inner and -hz + inner <= z < hz - inner

    def hinge(self) -> np.ndarray:
        """The hinge axis's point at mid height, in the cabinet frame."""
        d, w, _ = self.kind.size
        return np.array((d / 2 + self.kind.door_thickness / 2, -w / 2, 0.0))

    def angle(self, openness: float) -> float:
        """The joint angle of an openness (the door turns outwards: negative about z)."""
        return -float(openness) * math.radians(self.kind.max_open_deg)

    def door_pose(self, openness: float) -> Pose:
        """The door's centre and orientation in the world at `openness`."""
        a = self.angle(openness)
        _, w, _ = self.kind.size
        centre = self.hinge() + np.array((-math.sin(a) * w / 2, math.cos(a) * w / 2, 0.0))
        world = self.world(centre)
        return Pose(tuple(float(v) for v in world), quaternion_from_yaw(self.pose.yaw + a))

    def door_half_extents(self) -> tuple[float, float, float]:
        _, w, h = self.kind.size
        return (self.kind.door_thickness / 2, w / 2, h / 2)

    def handle_point(self, openness: float) -> np.ndarray:
        """The handle's point on the door's outer face, in the world."""
        a = self.angle(openness)
        _, w, _ = self.kind.size
        along = w - HANDLE_INSET
        out = self.kind.door_thickness / 2
        local = self.hinge() + np.array((-math.sin(a) * along + math.cos(a) * out,
                                         math.cos(a) * along + math.sin(a) * out, 0.0))
        return self.world(local)


def build_cabinet(client: int, name: str, type_name: str, kind: CabinetType, pose: Pose) -> tuple[Body, Cabinet]:
    """The carcass as a static base, the door as a revolute link at its hinge."""
    d, w, h = kind.size
    t = kind.wall
    panels = [  # (half extents, centre) in the cabinet frame
        ((t / 2, w / 2, h / 2), (-d / 2 + t / 2, 0.0, 0.0)),  # back
        ((d / 2, t / 2, h / 2), (0.0, -w / 2 + t / 2, 0.0)),  # sides
        ((d / 2, t / 2, h / 2), (0.0, w / 2 - t / 2, 0.0)),
        ((d / 2, w / 2, t / 2), (0.0, 0.0, -h / 2 + t / 2)),  # bottom
        ((d / 2, w / 2, t / 2), (0.0, 0.0, h / 2 - t / 2)),  # top
    ]
    n = len(panels)
    col = p.createCollisionShapeArray(
        [p.GEOM_BOX] * n, halfExtents=[he for he, _ in panels], collisionFramePositions=[c for _, c in panels],
        physicsClientId=client,
    )
    vis = p.createVisualShapeArray(
        [p.GEOM_BOX] * n, halfExtents=[he for he, _ in panels], visualFramePositions=[c for _, c in panels],
        rgbaColors=[kind.color] * n, physicsClientId=client,
    )
    door_half = (kind.door_thickness / 2, w / 2, h / 2)
    door_col = p.createCollisionShape(p.GEOM_BOX, halfExtents=door_half, collisionFramePosition=(0, w / 2, 0),
                                      physicsClientId=client)
    handle_at = (kind.door_thickness / 2 + HANDLE_SIZE[0] / 2, w - HANDLE_INSET, 0.0)
    door_vis = p.createVisualShapeArray(
        [p.GEOM_BOX, p.GEOM_BOX], halfExtents=[door_half, [s / 2 for s in HANDLE_SIZE]],
        visualFramePositions=[(0, w / 2, 0), handle_at],
        rgbaColors=[kind.door_color, (0.15, 0.15, 0.15, 1.0)], physicsClientId=client,
    )
    cab = Cabinet(name, -1, kind, pose)
    bid = p.createMultiBody(
        0, col, vis, pose.position, pose.orientation,
        linkMasses=[0.0], linkCollisionShapeIndices=[door_col], linkVisualShapeIndices=[door_vis],
        linkPositions=[tuple(float(v) for v in cab.hinge())], linkOrientations=[(0, 0, 0, 1)],
        linkInertialFramePositions=[(0, 0, 0)], linkInertialFrameOrientations=[(0, 0, 0, 1)],
        linkParentIndices=[0], linkJointTypes=[p.JOINT_REVOLUTE], linkJointAxis=[(0, 0, 1)],
        physicsClientId=client,
    )
    p.changeDynamics(bid, -1, lateralFriction=1.0, restitution=1.0, physicsClientId=client)
    body = Body(name, type_name, BodyKind.FURNITURE, bid, col, cab.half_extents)
    return body, Cabinet(name, bid, kind, pose)


def openness(client: int, cab: Cabinet) -> float:
    angle = p.getJointState(cab.body_id, DOOR_LINK, physicsClientId=client)[0]
    value = -angle / math.radians(cab.kind.max_open_deg)
    return 0.0 if value < OPEN_TOLERANCE else min(1.0, float(value))


def set_openness(client: int, cab: Cabinet, value: float) -> None:
    p.resetJointState(cab.body_id, DOOR_LINK, cab.angle(value), 0.0, physicsClientId=client)


def door_state(cab: Cabinet, value: float) -> ObjectState:
    """The door as perception reports it: a static box at its current pose."""
    return ObjectState(f"{cab.name}_door", "door", cab.door_pose(value), cab.door_half_extents(),
                       movable=False, pickupable=False)


def handle_sight(client: int, config: WorldConfig, agent: AgentPose, cab: Cabinet, value: float) -> str:
    """Why the agent cannot see the handle ('' when it can): range, field of view, then a ray."""
    handle = cab.handle_point(value)
    dx, dy = handle[0] - agent.x, handle[1] - agent.y
    distance = math.hypot(dx, dy)
    if distance > config.visibility_range:
        return (f"its handle is {distance:.2f} m from the agent's axis > visibility range "
                f"{config.visibility_range:.2f} m")
    bearing = wrap_angle(math.atan2(dy, dx) - agent.yaw)
    half_fov = math.radians(config.field_of_view_deg) / 2
    if abs(bearing) > half_fov + 1e-12:
        return (f"its handle is outside the field of view (bearing {math.degrees(bearing):.0f} deg, "
                f"field of view +-{math.degrees(half_fov):.0f} deg)")
    eye = np.array((agent.x, agent.y, config.eye_height))
    ray = handle - eye
    end = handle + 0.01 * ray / np.linalg.norm(ray)  # just into the door
    hit = p.rayTest(eye.tolist(), end.tolist(), collisionFilterMask=RAY_MASK, physicsClientId=client)[0]
    if hit[0] == cab.body_id and hit[1] == DOOR_LINK:
        return ""
    return "its handle is occluded (no ray from the eye reaches it)"


def swing(client: int, cab: Cabinet, start: float, end: float, obstacles: dict[int, str]) -> str:
    """Turn the door from `start` to `end` openness, checking the sweep against `obstacles`
    (body id -> name). On a hit the door goes back to `start`; returns the body hit ('' if none)."""
    turn = abs(cab.angle(end) - cab.angle(start))
    n = max(1, math.ceil(turn / SWING_STEP))
    for i in range(1, n + 1):
        set_openness(client, cab, start + (end - start) * i / n)
        for bid, name in obstacles.items():
            points = p.getClosestPoints(cab.body_id, bid, 0.0, linkIndexA=DOOR_LINK, physicsClientId=client)
            if any(pt[8] < -1e-3 for pt in points):
                set_openness(client, cab, start)
                return name
    return ""


def operate(world, name: str, target: float) -> Outcome:
    """OpenObject (target > current) or CloseObject (target 0) on the World's cabinet `name`."""
    cab = world.cabinet(name)
    if cab is None:
        return Outcome.failure(f"{name} is not openable")
    c = world.client
    now = openness(c, cab)
    verb = "open" if target > now else "close"
    if abs(target - now) < OPEN_TOLERANCE:
        return Outcome.failure(f"{name} is already {'open' if now > 0 else 'closed'}")
    why = handle_sight(c, world.config, world.agent, cab, now)
    if why:
        return Outcome.failure(f"cannot {verb} {name}: {why}")
    obstacles = world.swing_obstacles()
    hit = swing(c, cab, now, target, obstacles)
    if hit:
        return Outcome.failure(f"cannot {verb} {name}: the door would hit {hit} as it swings")
    return Outcome.success()
