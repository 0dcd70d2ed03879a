"""PickupObject of an object inside a cabinet (PDDL ``(pick-inside ?o ?p ?c ?q)``).

The world's PickupObject is the same as ``pick``'s (visible, in reach, held without collision):
the object is only visible through the open door. A separate schema lets the planner require the
door open and take agent positions in front of the opening (``sample-reach-in-position``).
"""

from __future__ import annotations

from dataclasses import dataclass

from afford.actions.base import ActionType, Judgement
from afford.geometry.poses import AgentPose, Pose
from afford.scene import Outcome


@dataclass(frozen=True)
class PickInside:
    obj: str
    pose: Pose
    cabinet: str
    conf: AgentPose

    @classmethod
    def bind(cls, action) -> PickInside:
        obj, pose, cabinet, conf = action.args
        return cls(obj, pose, cabinet, conf)

    def execute(self, world) -> Outcome:
        return world.pickup(self.obj)

    def judge(self, world) -> Judgement:
        return Judgement()

    def describe(self) -> str:
        return f"pick {self.obj} from inside {self.cabinet}"

    def label(self) -> str:
        return f"pick {self.obj} from {self.cabinet}"


ACTION = ActionType("pick-inside", PickInside.bind)
