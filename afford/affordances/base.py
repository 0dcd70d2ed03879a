"""The sampler interface both methods implement.

A sampler proposes raw candidates from what is perceived only. The domain's streams filter them
through the same geometric tests for both methods, so the methods differ in the proposals alone.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Protocol

import numpy as np

from afford.geometry.poses import AgentPose, Pose
from afford.scene import ObjectState, Observation


class AffordanceSampler(Protocol):
    name: str
    # Optional: names of actions ("pick", ...) after whose success the episode runner should
    # perceive again and replan from the current state. Read through `replan_after(sampler)`.
    # replan_after: frozenset[str]

    def can(self, obj: ObjectState, action: str) -> bool:
        """False when this sampler knows `obj` cannot do `action` ("pickup" or "drop")."""

    def pick_positions(
        self, obj: ObjectState, obs: Observation, *, rng: np.random.Generator
    ) -> Iterator[AgentPose]:
        """Endless agent poses from which `obj`, at its perceived pose, may be picked up."""

    def drop_positions(
        self, obj: ObjectState, target: Pose, obs: Observation, *, rng: np.random.Generator
    ) -> Iterator[tuple[AgentPose, float]]:
        """Endless (agent pose, hand height) from which dropping the held `obj` may make it rest
        at `target`."""


def replan_after(sampler) -> frozenset[str]:
    """The actions after whose success `sampler`'s method asks to replan (none by default)."""
    return frozenset(getattr(sampler, "replan_after", frozenset()))
