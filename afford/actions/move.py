"""MoveAgent: follow a planned path, checked against the world as it is when it runs.

PDDL: ``(move ?q1 ?t ?q2)``. Nothing is learned for it: paths come from the motion stream.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from afford.actions.base import ActionType, Judgement
from afford.geometry.poses import AgentPose
from afford.scene import Outcome


@dataclass(frozen=True)
class Move:
    start: AgentPose
    trajectory: Any  # afford.domain.streams.Trajectory: .waypoints, .length
    end: AgentPose

    @classmethod
    def bind(cls, action) -> Move:
        start, trajectory, end = action.args
        return cls(start, trajectory, end)

    def execute(self, world) -> Outcome:
        return world.move_agent(list(self.trajectory.waypoints))

    def judge(self, world) -> Judgement:
        return Judgement()

    def describe(self) -> str:
        return f"move along {self.trajectory!r} to {self.end!r}"

    def label(self) -> str:
        return f"move {self.trajectory.length:.1f} m"


ACTION = ActionType("move", Move.bind)
