"""The cabinet side of the domain (tasks 4 and 5): init facts from what is perceived, and the
streams "agent positions for opening and closing an object" (sample-openable-position,
sample-closable-position), agent positions for reaching into an open cabinet
(sample-reach-in-position), and the open door's collision test on paths (test-cfree-traj-door).

Everything here reads the Observation only: a cabinet is perceived as its carcass box
(`openable`, `openness`, its yaw = the way its front faces) and its door as a box named
``<cabinet>_door``; the door's geometry follows from these two boxes (afford.geometry.door).

The open and close positions are the method's (``sampler.open_positions`` / ``close_positions``:
hand, careful or learned, afford/affordances/), filtered by the test every method shares: the
agent's disc is clear of everything perceived and of the door where the action starts and ends it
(the swing in between is the method's to judge: the hand design ignores it, careful checks it). A sampler that cannot operate a cabinet (``sampler.can(cabinet, "open")`` false, e.g. the
learned sampler with no model for its type) makes the stream propose nothing. The reach-in
proposals are hand-designed and shared by every method: in front of the opening, with a line of
sight through it.
"""

from __future__ import annotations

import math

import numpy as np

from afford.geometry.collision import path_collides
from afford.geometry.door import DOOR_TURN, HANDLE_INSET, door_at, door_name, frame, handle_at
from afford.geometry.poses import AgentPose, Pose
from afford.scene import ObjectState, Observation

__all__ = ["DOOR_TURN", "HANDLE_INSET", "CabinetStreams", "cabinets", "contains", "door_at", "door_name",
           "facts", "handle_at", "stream_map"]

REACH_IN = (0.35, 0.9)  # m in front of the opening: where it stands to pick from inside
VIEW_MARGIN = 0.05  # m kept inside the visibility range


def cabinets(obs: Observation) -> list[ObjectState]:
    return [o for o in obs.objects if o.openable]


def _frame(cab: ObjectState):
    return frame(cab)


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

    def _others(self, c: str) -> list[ObjectState]:
        return [o for o in self.ctx.obs.objects if o.name != door_name(c)]

    def _operable(self, c: str, action: str, openness: float, positions):
        """The method's positions for `action` on `c`, each clear of everything perceived and of
        the door where it is when the action starts (`openness`) and where it ends (1 - openness;
        the swing in between is the method's to judge): at most `max_draws` candidates per call,
        then None for this call."""
        cab, door = self._parts(c)
        if not self.ctx.sampler.can(cab, action):
            return
        obstacles = self._others(c) + [door_at(cab, door, openness), door_at(cab, door, 1.0 - openness)]
        candidates = positions(cab, self.ctx.obs, rng=self.ctx.rng)
        while True:
            found = None
            for _, q in zip(range(self.ctx.max_draws), candidates, strict=False):
                if self.ctx.conf_free(q, obstacles):
                    found = (q,)
                    break
            yield found

    def sample_openable_position(self, c: str):
        yield from self._operable(c, "open", 0.0, self.ctx.sampler.open_positions)

    def sample_closable_position(self, c: str):
        yield from self._operable(c, "close", 1.0, self.ctx.sampler.close_positions)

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
