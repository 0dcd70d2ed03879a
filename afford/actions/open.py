"""OpenObject: turn a cabinet's door open, as AI2-Thor does.

PDDL: ``(open ?c ?q)``. The world refuses it unless the door's handle is visible (within the
visibility range, in the field of view, an unobstructed ray) and the door, as it swings, hits
neither the agent nor a movable object (afford.sim.articulated). Judged by the openness reached.
The agent positions come from the stream ``sample-openable-position`` (afford/domain/cabinets.py),
which asks the method's sampler (``open_positions``).

Learned affordance "open" (and "close", afford/actions/close.py): the agent pose in the handle's
planar frame (afford.geometry.door.handle_frame: origin at the handle, x along the door's outward
normal, at the openness the action starts from), learned per cabinet type.

Collection: the cabinet stands alone at the centre of an empty room (afford.actions.room), its
door closed (open) before each attempt; the agent is drawn uniformly over a disc of radius
``DOOR_RADIUS`` around the handle, its heading within a quarter turn either side of the bearing to
the handle (a broad proposal: uniform over that half circle); params = that pose in the handle
frame; success = the agent can stand there (World.agent_collisions is empty) and World.open_object
(close_object) succeeds. Held-out trial: the sampler proposes one agent pose from the Observation
of the room; success = the same two checks. The door is put back by the actions themselves, from
``RESET`` (cabinet-frame positions from which each works), never by reaching into the simulator.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from afford.actions.base import ActionType, Judgement, LearningRoom
from afford.actions.pickup import facing_from_heading, heading_from_facing
from afford.actions.space import ActionSpace
from afford.geometry.door import cabinet_parts, from_handle_frame, handle_at, to_handle_frame
from afford.geometry.poses import AgentPose, planar_to_world, wrap_angle
from afford.scene import Observation, Outcome

FULLY_OPEN = 1.0  # the openness OpenObject turns the door to (AI2-Thor's default moveMagnitude)
DOOR_RADIUS = 1.8  # m: the collection proposal's disc around the handle
# Where the learning room's door is put back from (cabinet frame, x-y; the agent faces the handle):
# in front of the closed door to open it, on the open door's outer side (-y) to close it; both
# clear of the swing.
RESET = {"open": (1.1, 0.25), "close": (0.9, -0.8)}


@dataclass(frozen=True)
class Open:
    cabinet: str
    conf: AgentPose

    @classmethod
    def bind(cls, action) -> Open:
        cabinet, conf = action.args
        return cls(cabinet, conf)

    def execute(self, world) -> Outcome:
        return world.open_object(self.cabinet, FULLY_OPEN)

    def judge(self, world) -> Judgement:
        left = FULLY_OPEN - world.openness(self.cabinet)
        return Judgement(missed=left > 1e-3, miss=f"{self.cabinet} opened only to {1 - left:.2f}",
                         detail=f"{self.cabinet} open ({1 - left:.2f})")

    def describe(self) -> str:
        return f"open {self.cabinet} from {self.conf!r}"

    def label(self) -> str:
        return f"open {self.cabinet}"


def door_space(action: str) -> ActionSpace:
    return ActionSpace(
        action,
        ("dx", "dy", "dyaw"),
        (False, False, True),
        "agent pose (m, m, rad) in the planar frame of the door's handle at the openness the action "
        "starts from: origin at the handle, x along the door's outward normal",
        # as pickup's: the heading measured from the bearing to the handle is one compact interval
        ("dx", "dy", "facing"),
        "facing = wrap(dyaw - atan2(-dy, -dx)): heading relative to the bearing to the handle",
        facing_from_heading,
        heading_from_facing,
    )


class DoorLearning:
    """The learning part shared by OpenObject (``start`` 0) and CloseObject (``start`` 1)."""

    subject = "cabinet"  # learned per cabinet type (catalogue ``cabinets``), not per object type

    def __init__(self, affordance: str, start: float):
        self.affordance = affordance
        self.space = door_space(affordance)
        self.start = start

    def _act(self, room: LearningRoom) -> Outcome:
        if self.start == 0.0:
            return room.w.open_object(room.name, FULLY_OPEN)
        return room.w.close_object(room.name)

    def _reset(self, room: LearningRoom) -> None:
        """Put the door at `start` with the actions themselves, from RESET."""
        if abs(room.w.openness(room.name) - self.start) < 1e-3:
            return
        obs = room.w.perceive()
        cab, door = cabinet_parts(obs, room.name)
        undo_open = self.start == 1.0
        x, y = RESET["open" if undo_open else "close"]
        at = planar_to_world(AgentPose(x, y, 0.0), cab.pose.xy, cab.pose.yaw)
        handle, _ = handle_at(cab, door, 1.0 - self.start)
        room.w.set_agent(AgentPose(at.x, at.y, math.atan2(handle[1] - at.y, handle[0] - at.x)))
        undo = room.w.open_object(room.name) if undo_open else room.w.close_object(room.name)
        if not undo.ok:
            raise RuntimeError(f"cannot reset the learning room's door: {undo.reason}")

    def place(self, room: LearningRoom, pose=None) -> tuple[Observation, object]:
        """The room ready for one trial (the cabinet stays where it stands; `pose` is unused):
        its Observation and the perceived cabinet."""
        self._reset(room)
        obs = room.w.perceive()
        return obs, obs.object(room.name)

    def _tried(self, room: LearningRoom, agent: AgentPose) -> bool:
        room.w.set_agent(agent)
        return not room.w.agent_collisions(agent) and self._act(room).ok

    def proposal(self, room: LearningRoom) -> dict:
        return {"cabinet": "alone at the room's centre", "door": f"openness {self.start:g} before each attempt",
                "agent": f"uniform over a disc of radius {DOOR_RADIUS:g} m around the handle",
                "agent_yaw": "uniform within +-90 deg of the bearing to the handle"}

    def attempt(self, room: LearningRoom, *, rng: np.random.Generator) -> tuple[tuple | None, bool]:
        obs, cab = self.place(room)
        door = obs.object(cabinet_parts(obs, room.name)[1].name)
        r = DOOR_RADIUS * math.sqrt(rng.uniform())
        theta = rng.uniform(-math.pi, math.pi)
        aside = rng.uniform(-math.pi / 2, math.pi / 2)
        local = AgentPose(r * math.cos(theta), r * math.sin(theta), wrap_angle(theta + math.pi + aside))
        agent = from_handle_frame(local, cab, door, self.start)
        ok = self._tried(room, agent)
        rel = to_handle_frame(agent, cab, door, self.start)
        return (rel.x, rel.y, rel.yaw), ok

    def trial(self, room: LearningRoom, sampler, obj, pose, obs, *, rng: np.random.Generator) -> bool:
        positions = sampler.open_positions if self.start == 0.0 else sampler.close_positions
        agent = next(iter(positions(obj, obs, rng=rng)), None)
        if agent is None:  # the sampler cannot operate it
            return False
        return self._tried(room, agent)


ACTION = ActionType("open", Open.bind, DoorLearning("open", 0.0))
