"""Data collection: each object type alone in an empty room, trying each action at random.

Per attempt the action's learning part (afford/actions/<action>.py, found through
``actions.AFFORDANCES``) puts the object and the agent at random, draws the action's parameters
from a broad proposal, executes the action in physics, and returns the parameters (in the object's
own planar frame, see the action's ``space``) and the outcome.

Seeding: each (seed, type, action, purpose) gets its own generator, the ``collection`` stream of
:mod:`afford.seeding`, with stable keys hashed from the names, so a type's data does not depend on
which other types are learned alongside it. That generator spawns the World's (release noise) and
the proposal's children.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

from afford.actions import LearningRoom, learning
from afford.actions.room import OBJECT, empty_room, subject_kind
from afford.affordances.careful import HeldOffset, held_offset
from afford.config import Catalogue, WorldConfig
from afford.geometry.poses import AgentPose, Pose
from afford.seeding import Stream, rng

__all__ = ["OBJECT", "Collection", "collect", "collection_part", "empty_room", "generator_for"]


def generator_for(seed: int, object_type: str, action: str, purpose: str) -> np.random.Generator:
    return rng(Stream.COLLECTION, seed, object_type, action, purpose)


@dataclass(frozen=True, eq=False)
class Collection:
    """Every attempt of one (type, action): params (n, d) in the action's frame (NaN where the
    attempt defined none, e.g. a refused drop) and whether it succeeded."""

    object_type: str
    action: str
    params: np.ndarray
    success: np.ndarray
    proposal: Mapping[str, object] = field(default_factory=dict)
    held_offset: HeldOffset | None = None
    """Drop: where the object sits in the hand, perceived once in the collection's room
    (:func:`perceived_held_offset`); None for other actions."""

    @property
    def attempts(self) -> int:
        return int(self.success.size)

    def successes(self, first: int | None = None) -> np.ndarray:
        """The parameters of the successes among the first `first` attempts (default: all)."""
        n = self.attempts if first is None else min(int(first), self.attempts)
        return self.params[:n][self.success[:n]]

    def prefix(self, first: int) -> Collection:
        return Collection(self.object_type, self.action, self.params[:first], self.success[:first],
                          self.proposal, self.held_offset)


def collection_part(action: str, drop_heights: str):
    """The learning part a collection of `action` runs: drop's with its hand heights spanning
    `drop_heights` (afford.actions.drop.HEIGHT_SPANS); None (the action's own) for the others."""
    if action != "drop":
        return None
    from afford.actions.drop import DropLearning

    return DropLearning(heights=drop_heights)


def perceived_held_offset(room: LearningRoom) -> HeldOffset:
    """Where the room's object sits in the hand, read from perception exactly as careful reads it
    (afford.affordances.careful.held_offset): held at the default height by an agent near the
    room's centre, then perceived. It is put back on the floor afterwards; no physics step runs."""
    home = Pose.from_xyz_yaw(0.0, 0.0, room.half_z)
    room.w.set_object_pose(room.name, home)
    room.w.set_agent(AgentPose(-1.0, 0.0, 0.0))
    room.w.hold(room.name, room.world.default_hand_height)
    obs = room.w.perceive()
    off = held_offset(obs.object(room.name), obs, room.world, room.world.default_hand_height)
    room.w.set_object_pose(room.name, home)
    return off


def collect(
    catalogue: Catalogue,
    object_type: str,
    action: str,
    attempts: int,
    *,
    seed: int,
    world: WorldConfig | None = None,
    on_attempt: Callable[[], None] | None = None,
    enough: int | None = None,
    part=None,
) -> Collection:
    """Try `action` on `object_type` up to `attempts` times in an empty room, stopping early once
    `enough` attempts succeeded (None: never). Attempts are sequential draws, so a collection that
    stopped after n attempts is exactly the first n of a full one. `part` replaces the action's
    learning part (e.g. drop's under another success rule, for a measurement)."""
    from afford.sim import World  # pybullet only here

    world = world or WorldConfig()
    part = part if part is not None else learning(action)
    if attempts <= 0:
        raise ValueError(f"attempts must be positive, got {attempts}")
    if enough is not None and enough <= 0:
        raise ValueError(f"enough must be positive, got {enough}")
    kind = subject_kind(catalogue, object_type)
    world_rng, proposal_rng = generator_for(seed, object_type, action, "collect").spawn(2)
    params = np.full((attempts, part.space.dimension), np.nan)
    success = np.zeros(attempts, dtype=bool)
    with World(empty_room(catalogue, object_type, world), catalogue, world, rng=world_rng) as w:
        room = LearningRoom(w, kind, world, OBJECT)
        proposal = part.proposal(room)
        offset = perceived_held_offset(room) if action == "drop" else None
        for i in range(attempts):
            row, success[i] = part.attempt(room, rng=proposal_rng)
            if row is not None:
                params[i] = row
            if on_attempt is not None:
                on_attempt()
            if enough is not None and int(success[: i + 1].sum()) >= enough:
                params, success = params[: i + 1], success[: i + 1]
                break
    return Collection(object_type, action, params, success, dict(proposal), offset)
