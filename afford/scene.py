"""What a world is built from (SceneSpec) and what the agent perceives of it (Observation).

Both are plain frozen dataclasses with no pybullet in sight: scene generators produce a
SceneSpec, `afford.sim.World` builds it, and `World.perceive()` returns an Observation, which is
all that streams and samplers may look at.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

from afford.geometry.poses import AgentPose, Pose, Vec3


@dataclass(frozen=True)
class FurnitureSpec:
    """A static piece of furniture: `type` names an entry of the catalogue's `furniture`."""

    name: str
    type: str
    pose: Pose  # centre of its box


@dataclass(frozen=True)
class ObjectSpec:
    """A movable object: `type` names an entry of the catalogue's `objects`."""

    name: str
    type: str
    pose: Pose  # centre of its box


@dataclass(frozen=True)
class SceneSpec:
    furniture: tuple[FurnitureSpec, ...]
    objects: tuple[ObjectSpec, ...]
    agent: AgentPose
    room_size: float = 6.0

    def object(self, name: str) -> ObjectSpec:
        for spec in self.objects:
            if spec.name == name:
                return spec
        raise KeyError(name)


@dataclass(frozen=True)
class ObjectState:
    """One perceived body: its oriented bounding box (centre = pose.position, axes = pose's)."""

    name: str
    type: str
    pose: Pose
    half_extents: Vec3
    movable: bool
    pickupable: bool
    shape: str = "box"
    # the pivot's world position (AI2-Thor metadata's `position`), for movable objects: the point
    # the hand holds; the box's axes are the pivot frame's. None where a producer does not report it.
    pivot: Vec3 | None = None
    openable: bool = False  # a cabinet with a hinged door (AI2-Thor's `openable`)
    openness: float = 0.0  # AI2-Thor's `openness`: 0 closed, 1 fully open; `is_open` = openness > 0

    @property
    def is_open(self) -> bool:
        return self.openness > 0.0


@dataclass(frozen=True)
class Observation:
    """All a sampler may see: every body's name, type, pose and box, and the agent's state."""

    objects: tuple[ObjectState, ...]
    agent: AgentPose
    holding: str | None = None
    room_size: float = 6.0
    _index: dict = field(default=None, init=False, repr=False, compare=False, hash=False)

    def object(self, name: str) -> ObjectState:
        if self._index is None:
            object.__setattr__(self, "_index", {o.name: o for o in self.objects})
        try:
            return self._index[name]
        except KeyError:
            raise KeyError(f"no object named {name!r} in the observation") from None

    @property
    def movable(self) -> tuple[ObjectState, ...]:
        return tuple(o for o in self.objects if o.movable)

    @property
    def static(self) -> tuple[ObjectState, ...]:
        return tuple(o for o in self.objects if not o.movable)


class OutcomeStatus(Enum):
    OK = "ok"
    FAILED = "failed"


@dataclass(frozen=True)
class Outcome:
    """What an action did: ok, or failed with a reason a person can read."""

    status: OutcomeStatus
    reason: str = ""

    @classmethod
    def success(cls) -> Outcome:
        return cls(OutcomeStatus.OK)

    @classmethod
    def failure(cls, reason: str) -> Outcome:
        return cls(OutcomeStatus.FAILED, reason)

    @property
    def ok(self) -> bool:
        return self.status is OutcomeStatus.OK
