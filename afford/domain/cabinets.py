"""The cabinet side of the domain (tasks 4 and 5): init facts from what is perceived, and the
streams "agent positions for opening and closing an object" (sample-openable-position,
sample-closable-position), agent positions for reaching into an open cabinet
(sample-reach-in-position), and the open door's collision test on paths (test-cfree-traj-door).

Everything here reads the Observation only: a cabinet is perceived as its carcass box
(`openable`, `openness`, its yaw = the way its front faces) and its door as a box named
``<cabinet>_door``. The door's geometry follows from these two boxes: it hangs on a vertical hinge
at the front's -y edge and turns outwards by up to DOOR_TURN (AI2-Thor's openness 1 = a right angle).

The open/close/reach-in proposals are the hand-designed ones, shared by every method (learned
open/close models are not implemented): a ring around the handle, facing it, on the outer side of
the door, and clear of the door's whole swing.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from afford.geometry.collision import agent_collides, path_collides
from afford.geometry.poses import AgentPose, Pose, quaternion_from_yaw
from afford.scene import ObjectState, Observation

DOOR_TURN = math.pi / 2  # rad the door turns between openness 0 and 1
HANDLE_INSET = 0.05  # m from the door's free edge to its handle (the handle is on the outer face)
SWING_SAMPLES = 7  # door poses checked along a swing
RING = (0.5, 1.3)  # m from the handle: where the hand design stands to open or close
REACH_IN = (0.35, 0.9)  # m in front of the opening: where it stands to pick from inside
VIEW_MARGIN = 0.05  # m kept inside the visibility range
SWING_CLEARANCE = 0.05  # m between the agent's disc and the swinging door
# Held objects hide what lies behind them (AI2-Thor: the hand is always in the camera's view), and
# the eye looks down on a handle over the hand. So the agent faces the handle turned by this much
# to one side, and the ray to the handle passes beside whatever it holds (within a 90 deg view).
ASIDE = (math.radians(30), math.radians(40))


def door_name(cabinet: str) -> str:
    return f"{cabinet}_door"


def cabinets(obs: Observation) -> list[ObjectState]:
    return [o for o in obs.objects if o.openable]


def _frame(cab: ObjectState):
    c, s = math.cos(cab.pose.yaw), math.sin(cab.pose.yaw)
    return np.array(cab.pose.xy), np.array(((c, -s), (s, c)))


def door_at(cab: ObjectState, door: ObjectState, openness: float) -> ObjectState:
    """The door's box at `openness`, from the perceived cabinet and door boxes."""
    hx, hy, _ = cab.half_extents
    t = door.half_extents[0]
    origin, rot = _frame(cab)
    a = -openness * DOOR_TURN
    hinge = np.array((hx + t, -hy))
    centre = hinge + np.array((-math.sin(a) * hy, math.cos(a) * hy))
    xy = origin + rot @ centre
    pose = Pose((float(xy[0]), float(xy[1]), door.pose.z), quaternion_from_yaw(cab.pose.yaw + a))
    return dataclasses.replace(door, pose=pose)


def handle_at(cab: ObjectState, door: ObjectState, openness: float) -> tuple[np.ndarray, np.ndarray]:
    """(handle point in x-y, the door's outward normal) at `openness`."""
    hx, hy, _ = cab.half_extents
    t = door.half_extents[0]
    origin, rot = _frame(cab)
    a = -openness * DOOR_TURN
    along = 2 * hy - HANDLE_INSET
    hinge = np.array((hx + t, -hy))
    point = hinge + np.array((-math.sin(a) * along + math.cos(a) * t, math.cos(a) * along + math.sin(a) * t))
    normal = rot @ np.array((math.cos(a), math.sin(a)))
    return origin + rot @ point, normal


def contains(cab: ObjectState, obj: ObjectState) -> bool:
    """Does the perceived object's centre lie inside the cabinet's box?"""
    origin, rot = _frame(cab)
    x, y = rot.T @ (np.array(obj.pose.xy) - origin)
    hx, hy, hz = cab.half_extents
    return abs(x) < hx and abs(y) < hy and abs(obj.pose.z - cab.pose.z) < hz


def facts(obs: Observation) -> list[tuple]:
    """Openable, IsOpen / IsClosed for every perceived cabinet; InsideAt for what lies inside."""
    out: list[tuple] = []
    for cab in cabinets(obs):
        out += [("Openable", cab.name), ("IsOpen" if cab.is_open else "IsClosed", cab.name)]
        for obj in obs.movable:
            if obj.name != obs.holding and contains(cab, obj):
                out.append(("InsideAt", obj.name, obj.pose, cab.name))
    return out


class CabinetStreams:
    """The cabinet streams over a StreamContext (afford.domain.streams)."""

    def __init__(self, ctx):
        self.ctx = ctx

    def _parts(self, c: str) -> tuple[ObjectState, ObjectState]:
        obs = self.ctx.obs
        return obs.object(c), obs.object(door_name(c))

    def _clear_of_swing(self, q: AgentPose, cab: ObjectState, door: ObjectState) -> bool:
        r = self.ctx.world.agent_radius + SWING_CLEARANCE
        swing = [door_at(cab, door, s) for s in np.linspace(0.0, 1.0, SWING_SAMPLES)]
        return not agent_collides(q, swing, radius=r)

    def _others(self, c: str) -> list[ObjectState]:
        return [o for o in self.ctx.obs.objects if o.name != door_name(c)]

    def _at_handle(self, c: str, openness: float):
        """Endless agent poses facing the handle (door at `openness`, turned ASIDE) from its outer
        side, within the visibility range, clear of the door's swing and of everything perceived."""
        cab, door = self._parts(c)
        handle, normal = handle_at(cab, door, openness)
        reach = min(RING[1], self.ctx.world.visibility_range - VIEW_MARGIN)
        obstacles = self._others(c)
        rng = self.ctx.rng
        while True:
            found = None
            for _ in range(self.ctx.max_draws):
                radius = rng.uniform(RING[0], reach)
                angle = rng.uniform(-math.pi, math.pi)
                offset = np.array((math.cos(angle), math.sin(angle)))
                if offset @ normal < 0.2:  # behind the door, or edge-on: the door hides its handle
                    continue
                x, y = handle + radius * offset
                aside = rng.choice((-1.0, 1.0)) * rng.uniform(*ASIDE)
                q = AgentPose(float(x), float(y), float(math.atan2(-offset[1], -offset[0]) + aside))
                if self._clear_of_swing(q, cab, door) and self.ctx.conf_free(q, obstacles):
                    found = (q,)
                    break
            yield found

    def sample_openable_position(self, c: str):
        yield from self._at_handle(c, 0.0)

    def sample_closable_position(self, c: str):
        yield from self._at_handle(c, 1.0)

    def sample_reach_in_position(self, o: str, p: Pose, c: str):
        """Endless agent poses in front of the opening, facing the object, within range, with a
        line of sight from the eye through the opening, clear of the open door."""
        ctx = self.ctx
        cab, door = self._parts(c)
        open_door = door_at(cab, door, 1.0)
        obstacles = [x for x in self._others(c) if x.name != o] + [open_door]
        origin, rot = _frame(cab)
        hx, hy, hz = cab.half_extents
        local_obj = rot.T @ (np.array(p.xy) - origin)
        while True:
            found = None
            for _ in range(ctx.max_draws):
                lx = hx + ctx.rng.uniform(*REACH_IN)
                ly = ctx.rng.uniform(-hy, hy)
                dx, dy = local_obj[0] - lx, local_obj[1] - ly
                if math.hypot(dx, dy) > ctx.world.visibility_range - VIEW_MARGIN:
                    continue
                if not self._sees_through_front(lx, ly, local_obj, p.z, cab, door):
                    continue
                xy = origin + rot @ np.array((lx, ly))
                q = AgentPose(float(xy[0]), float(xy[1]), float(math.atan2(dy, dx) + cab.pose.yaw))
                if ctx.conf_free(q, obstacles):
                    found = (q,)
                    break
            yield found

    def _sees_through_front(self, lx, ly, obj_xy, obj_z, cab: ObjectState, door: ObjectState) -> bool:
        """The eye-to-object segment crosses the front plane inside the opening (a panel's
        thickness, taken as the door's, in from each edge)."""
        hx, hy, hz = cab.half_extents
        wall = 2 * door.half_extents[0]
        eye = np.array((lx, ly, self.ctx.world.eye_height))
        target = np.array((obj_xy[0], obj_xy[1], obj_z))
        s = (eye[0] - hx) / (eye[0] - target[0])
        if not 0.0 < s < 1.0:
            return False
        y, z = eye[1:] + s * (target[1:] - eye[1:])
        top = cab.pose.z + hz - wall
        return abs(y) < hy - wall - 0.02 and z < top - 0.02

    def test_cfree_traj_door(self, t, c: str) -> bool:
        """The path misses the door, fully open."""
        cab, door = self._parts(c)
        return not path_collides(t.waypoints, door_at(cab, door, 1.0),
                                 radius=self.ctx.world.agent_radius + 0.02)


def stream_map(ctx) -> dict:
    """The cabinet streams, by their names in stream.pddl."""
    from afford.planner import from_gen_fn, from_test

    s = CabinetStreams(ctx)
    return {
        "sample-openable-position": from_gen_fn(s.sample_openable_position),
        "sample-closable-position": from_gen_fn(s.sample_closable_position),
        "sample-reach-in-position": from_gen_fn(s.sample_reach_in_position),
        "test-cfree-traj-door": from_test(s.test_cfree_traj_door),
    }
