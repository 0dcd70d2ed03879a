"""CloseObject: turn a cabinet's door shut, as AI2-Thor does.

PDDL: ``(close ?c ?q)``. The world refuses it unless the handle of the open door is visible and
the closing door hits neither the agent nor a movable object (afford.sim.articulated). Judged by
the openness left. Agent positions come from ``sample-closable-position`` (afford/domain/cabinets.py),
which asks the method's sampler (``close_positions``). Learned affordance "close": as "open"
(afford/actions/open.py), with the door open before each attempt and the handle frame taken at
openness 1.
"""

from __future__ import annotations

from dataclasses import dataclass

from afford.actions.base import ActionType, Judgement
from afford.actions.open import DoorLearning
from afford.geometry.poses import AgentPose
from afford.scene import Outcome


@dataclass(frozen=True)
class Close:
    cabinet: str
    conf: AgentPose

    @classmethod
    def bind(cls, action) -> Close:
        cabinet, conf = action.args
        return cls(cabinet, conf)

    def execute(self, world) -> Outcome:
        return world.close_object(self.cabinet)

    def judge(self, world) -> Judgement:
        left = world.openness(self.cabinet)
        return Judgement(missed=left > 1e-3, miss=f"{self.cabinet} left open ({left:.2f})",
                         detail=f"{self.cabinet} closed")

    def describe(self) -> str:
        return f"close {self.cabinet} from {self.conf!r}"

    def label(self) -> str:
        return f"close {self.cabinet}"


ACTION = ActionType("close", Close.bind, DoorLearning("close", 1.0))
