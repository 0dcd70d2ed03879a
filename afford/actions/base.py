"""What every action is made of: a typed step bound from the plan, and, if the action has an
affordance to learn, its learning part. `registry.ACTIONS` maps PDDL action names to them."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from afford.actions.space import ActionSpace
from afford.scene import ObjectState, Observation, Outcome


@dataclass(frozen=True)
class Judgement:
    """Did an executed step do what was planned? `error_m` measures how far off it came (drops:
    the landing error, x-y); `missed` says it came too far off, `miss` says so in words."""

    error_m: float | None = None
    missed: bool = False
    miss: str = ""  # e.g. "drop came to rest 16 cm from its planned pose"
    detail: str = ""  # e.g. "rests 16.0 cm from the planned pose"


class Step(Protocol):
    """One action of a plan, its arguments bound by name."""

    def execute(self, world) -> Outcome:
        """Run it in the World (physics decides what happens)."""

    def judge(self, world) -> Judgement:
        """After a successful execute(): did it do what the plan meant it to?"""

    def describe(self) -> str:
        """One line for tables and episode records."""

    def label(self) -> str:
        """A few words for a storyboard panel."""


@dataclass(frozen=True)
class UnknownStep:
    """An action no module knows: the world refuses it."""

    name: str
    args: tuple

    def execute(self, world) -> Outcome:
        return Outcome.failure(f"unknown action {self.name!r}")

    def judge(self, world) -> Judgement:
        return Judgement()

    def describe(self) -> str:
        return f"{self.name} {self.args}"

    def label(self) -> str:
        return self.name


@dataclass(frozen=True)
class LearningRoom:
    """An empty room with one object of `kind` named `name` in a World (`w`), for learning."""

    w: Any  # afford.sim.World
    kind: Any  # afford.config.ObjectType
    world: Any  # afford.config.WorldConfig
    name: str

    @property
    def half_z(self) -> float:
        return self.kind.half_extents[2]


class Learning(Protocol):
    """The learnable side of an action: its affordance's parameters, how attempts are made in an
    empty room (data collection), and how a sampler's proposal is tried (held-out success)."""

    affordance: str  # the name models, samplers and `afford learn` use ("pickup", "drop")
    space: ActionSpace

    def proposal(self, room: LearningRoom) -> Mapping[str, object]:
        """The broad proposal's description, stored with the model."""

    def attempt(self, room: LearningRoom, *, rng: np.random.Generator) -> tuple[tuple | None, bool]:
        """One random attempt: (its parameters in the space's frame, or None; success)."""

    def trial(self, room: LearningRoom, sampler, obj: ObjectState, pose, obs: Observation, *,
              rng: np.random.Generator) -> bool:
        """One held-out trial: the object (perceived as `obj`) is at `pose`; the sampler proposes
        once; did it work?"""


@dataclass(frozen=True)
class ActionType:
    """One action: its PDDL name (the schema is in domain.pddl), how a plan's Action becomes its
    typed step, and its learning part (None: nothing is learned for it)."""

    name: str
    bind: Callable[[Any], Step]
    learning: Learning | None = None
