"""PickupObject: the object jumps to the hand if it is visible, in reach and would not collide.

PDDL: ``(pick ?o ?p ?q)``. Learned affordance "pickup": the agent pose, in the object's planar
frame, from which the pickup succeeds.

Collection: the object at a random pose with a random yaw away from the walls; the agent drawn
uniformly over a disc of radius ``PICK_RADIUS`` around it with a uniform heading; params = that
agent pose in the object's planar frame; success = World.pickup ok. (Visibility range 1.5 m and a
90 deg field of view make about 14% of these succeed.) Held-out trial: the sampler proposes one
agent pose from the Observation; success = World.pickup ok.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from afford.actions.base import ActionType, Judgement, LearningRoom
from afford.actions.room import WALL_MARGIN, central_half_width
from afford.actions.space import ActionSpace
from afford.geometry.poses import AgentPose, Pose, planar_to_local, planar_to_world, wrap_angle
from afford.scene import Outcome

PICK_RADIUS = 2.0  # m: the collection proposal's disc around the object


@dataclass(frozen=True)
class Pick:
    obj: str
    pose: Pose
    conf: AgentPose

    @classmethod
    def bind(cls, action) -> Pick:
        obj, pose, conf = action.args
        return cls(obj, pose, conf)

    def execute(self, world) -> Outcome:
        return world.pickup(self.obj)

    def judge(self, world) -> Judgement:
        return Judgement()

    def describe(self) -> str:
        return f"pick {self.obj}"

    def label(self) -> str:
        return f"pick {self.obj}"


def facing_from_heading(params: np.ndarray) -> np.ndarray:
    """(dx, dy, dyaw) -> (dx, dy, facing): the heading measured from the bearing to the object."""
    f = np.array(params, dtype=float, copy=True)
    f[:, 2] = wrap_angle(params[:, 2] - np.arctan2(-params[:, 1], -params[:, 0]))
    return f


def heading_from_facing(features: np.ndarray) -> np.ndarray:
    p = np.array(features, dtype=float, copy=True)
    p[:, 2] = wrap_angle(features[:, 2] + np.arctan2(-features[:, 1], -features[:, 0]))
    return p


SPACE = ActionSpace(
    "pickup",
    ("dx", "dy", "dyaw"),
    (False, False, True),
    "agent pose (m, m, rad) in the planar frame of the object's pose: origin at its centre, "
    "x along its yaw",
    # The heading of a successful pickup follows the bearing to the object (it must be in view),
    # so the raw dyaw is spread over the whole circle and tied to (dx, dy). Measured from the
    # bearing it is one compact interval, which a Gaussian kernel fits far better: held-out
    # pickup success went from about 0.55 to 0.72 at the same bandwidth rule.
    ("dx", "dy", "facing"),
    "facing = wrap(dyaw - atan2(-dy, -dx)): heading relative to the bearing to the object",
    facing_from_heading,
    heading_from_facing,
)


class PickupLearning:
    affordance = "pickup"
    space = SPACE

    def proposal(self, room: LearningRoom) -> dict:
        a = central_half_width(room.world, WALL_MARGIN)
        return {"object_xy": f"uniform in [-{a:g}, {a:g}]^2", "object_yaw": "uniform",
                "agent": f"uniform over a disc of radius {PICK_RADIUS:g} m around the object",
                "agent_yaw": "uniform"}

    def attempt(self, room: LearningRoom, *, rng: np.random.Generator) -> tuple[tuple | None, bool]:
        a = central_half_width(room.world, WALL_MARGIN)
        x, y = rng.uniform(-a, a, size=2)
        obj_yaw = rng.uniform(-math.pi, math.pi)
        r = PICK_RADIUS * math.sqrt(rng.uniform())
        theta, yaw = rng.uniform(-math.pi, math.pi, size=2)
        room.w.set_object_pose(room.name, Pose.from_xyz_yaw(x, y, room.half_z, obj_yaw))
        local = AgentPose(r * math.cos(theta), r * math.sin(theta), float(yaw))
        agent = planar_to_world(local, (x, y), obj_yaw)
        room.w.set_agent(agent)
        ok = room.w.pickup(room.name).ok
        rel = planar_to_local(agent, (x, y), obj_yaw)
        return (rel.x, rel.y, rel.yaw), ok

    def trial(self, room: LearningRoom, sampler, obj, pose, obs, *, rng: np.random.Generator) -> bool:
        agent = next(iter(sampler.pick_positions(obj, obs, rng=rng)), None)
        if agent is None:  # the sampler cannot pick it up
            return False
        room.w.set_agent(agent)
        ok = room.w.pickup(room.name).ok
        room.w.set_object_pose(room.name, pose)  # let go if it was picked up
        return ok


ACTION = ActionType("pick", Pick.bind, PickupLearning())
