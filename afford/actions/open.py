"""OpenObject: turn a cabinet's door open, as AI2-Thor does.

PDDL: ``(open ?c ?q)``. The world refuses it unless the door's handle is visible (within the
visibility range, in the field of view, an unobstructed ray) and the door, as it swings, hits
neither the agent nor a movable object (afford.sim.articulated). Judged by the openness reached.
The agent positions come from the stream ``sample-openable-position`` (afford/domain/cabinets.py);
nothing is learned for it yet.
"""

from __future__ import annotations

from dataclasses import dataclass

from afford.actions.base import ActionType, Judgement
from afford.geometry.poses import AgentPose
from afford.scene import Outcome

FULLY_OPEN = 1.0  # the openness OpenObject turns the door to (AI2-Thor's default moveMagnitude)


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


ACTION = ActionType("open", Open.bind)
