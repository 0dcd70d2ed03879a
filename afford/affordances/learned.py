"""The learned samplers: draws from each (object type, action) KDE, mapped to the world.

Each draw is a parameter vector in the object's own planar frame (see ``models.SPACES``). It is
mapped to the world through the object's pose as perceived now (pickup) or through the target
pose (drop; hand height = target z + dz). Open / close draws are agent poses in the planar frame of
the cabinet's handle (afford.geometry.door.handle_frame, at openness 0 for open and 1 for close),
mapped to the world through the cabinet and door as perceived now; the models are per cabinet type.
The sampler sees only the Observation and ObjectState it is given: never the simulator, never the
catalogue's grip.

A type with no model for an action (e.g. a cabinet type `afford learn` never saw) is treated as
unable to do it, with one warning, for pickup, drop, open and close alike: the stream then proposes
nothing and the planner looks for another way, or fails.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field

import numpy as np

from afford.affordances.careful import CarefulSampler
from afford.affordances.hand import DOOR_ACTIONS
from afford.affordances.model import AffordanceModel
from afford.config import WorldConfig
from afford.geometry.door import cabinet_parts, from_handle_frame
from afford.geometry.poses import AgentPose, Pose, planar_to_world
from afford.scene import ObjectState, Observation

log = logging.getLogger(__name__)

MAX_OUT_OF_REACH = 512  # consecutive draws outside the hand's heights before a drop gives up
HEIGHT_SLACK = 0.05
"""m: a drawn hand height at most this far outside the hand's range is moved to the range's end
instead of being drawn again. Collection releases small objects at the lowest height the hand
allows, so their models' dz centre on it and about half the KDE's draws fall just below it
(before this, the duck's model drew out of reach 512 times in a row on every target); releasing
5 cm higher or lower changes a landing far less than the release noise does."""


@dataclass(frozen=True)
class LearnedSampler:
    models: Mapping[tuple[str, str], AffordanceModel]
    world: WorldConfig = WorldConfig()
    batch: int = 16  # KDE draws per resample call (drawn lazily, consumed one at a time)
    name: str = "learned"
    on_draw: Callable[[np.ndarray], None] | None = field(default=None, compare=False, repr=False)
    """Called with every parameter vector drawn, before it is used (recording selection trials)."""
    _warned: set = field(default_factory=set, init=False, repr=False, compare=False)

    def _model(self, object_type: str, action: str) -> AffordanceModel | None:
        model = self.models.get((object_type, action))
        if model is None and (object_type, action) not in self._warned:
            self._warned.add((object_type, action))
            log.warning("no learned %s model for %r: the learned sampler treats it as impossible",
                        action, object_type)
        return model

    def can(self, obj: ObjectState, action: str) -> bool:
        model = self._model(obj.type, action)
        able = obj.openable if action in DOOR_ACTIONS else obj.pickupable
        return able and model is not None and model.possible

    def _draws(self, obj: ObjectState, action: str, rng: np.random.Generator,
               offset=None) -> Iterator[np.ndarray]:
        model = self._model(obj.type, action)
        if model is None or not model.possible:
            raise ValueError(f"the learned sampler cannot {action} {obj.type!r} (check can() first)")
        while True:
            for row in model.draws(self.batch, rng=rng, offset=offset):
                if self.on_draw is not None:
                    self.on_draw(row)
                yield row

    def pick_positions(
        self, obj: ObjectState, obs: Observation, *, rng: np.random.Generator
    ) -> Iterator[AgentPose]:
        frame_xy, frame_yaw = obj.pose.xy, obj.pose.yaw
        for dx, dy, dyaw in self._draws(obj, "pickup", rng):
            yield planar_to_world(AgentPose(float(dx), float(dy), float(dyaw)), frame_xy, frame_yaw)

    def drop_positions(
        self, obj: ObjectState, target: Pose, obs: Observation, *, rng: np.random.Generator
    ) -> Iterator[tuple[AgentPose, float]]:
        """Agent poses and hand heights from which the model expects `obj` to come to rest at
        `target`. Draws whose hand height the body cannot reach are drawn again, at most
        MAX_OUT_OF_REACH times in a row: then the iterator ends (the sampler cannot drop `obj`
        there, e.g. a model learned in a world whose hand reached lower). Heights within
        HEIGHT_SLACK of the range are moved into it."""
        frame_xy, frame_yaw = target.xy, target.yaw
        lo, hi = self.world.min_hand_height, self.world.max_hand_height
        misses = 0
        model = self.models.get((obj.type, "drop"))
        offset = None
        if model is not None and model.held_offset is not None:  # drawn where the object goes
            offset = CarefulSampler(self.world).offset(obj, obs)
        for dx, dy, dyaw, dz in self._draws(obj, "drop", rng, offset):
            hand_height = target.z + float(dz)
            if lo - HEIGHT_SLACK <= hand_height <= hi + HEIGHT_SLACK:
                hand_height = min(max(hand_height, lo), hi)
            if not lo <= hand_height <= hi:  # the body cannot reach it: draw again
                misses += 1
                if misses >= MAX_OUT_OF_REACH:
                    log.warning("the learned %s drop model draws no hand height in [%.2f, %.2f] m "
                                "for a target at z = %.2f m: it cannot drop it there",
                                obj.type, lo, hi, target.z)
                    return
                continue
            misses = 0
            agent = planar_to_world(AgentPose(float(dx), float(dy), float(dyaw)), frame_xy, frame_yaw)
            yield agent, hand_height


    def _door_positions(self, cab: ObjectState, obs: Observation, action: str, openness: float,
                        rng: np.random.Generator) -> Iterator[AgentPose]:
        _, door = cabinet_parts(obs, cab.name)
        for dx, dy, dyaw in self._draws(cab, action, rng):
            yield from_handle_frame(AgentPose(float(dx), float(dy), float(dyaw)), cab, door, openness)

    def open_positions(self, cab: ObjectState, obs: Observation, *, rng: np.random.Generator) -> Iterator[AgentPose]:
        return self._door_positions(cab, obs, "open", 0.0, rng)

    def close_positions(self, cab: ObjectState, obs: Observation, *, rng: np.random.Generator) -> Iterator[AgentPose]:
        return self._door_positions(cab, obs, "close", 1.0, rng)


@dataclass(frozen=True)
class GenericSampler(LearnedSampler):
    """The learned sampler of the generic models (one per action, over object types): draws for
    an object depend on its perceived features only (afford.affordances.generic), so it also
    serves types no model saw."""

    generic: Mapping[str, object] = field(default_factory=dict)  # action -> GenericModel
    name: str = "learned-generic"

    def can(self, obj: ObjectState, action: str) -> bool:
        if action in DOOR_ACTIONS:  # no generic door model: the per-type cabinet models, if given
            return LearnedSampler.can(self, obj, action)
        return obj.pickupable and action in self.generic

    def _draws(self, obj: ObjectState, action: str, rng: np.random.Generator,
               offset=None) -> Iterator[np.ndarray]:
        if action in DOOR_ACTIONS:
            yield from LearnedSampler._draws(self, obj, action, rng)
            return
        from afford.affordances.generic import perceived_features

        model = self.generic.get(action)
        if model is None:
            raise ValueError(f"no generic {action} model (check can() first)")
        features = perceived_features(obj)
        while True:
            for row in model.sample(features, self.batch, rng=rng):
                if self.on_draw is not None:
                    self.on_draw(row)
                yield row

    @staticmethod
    def _seen(obj: ObjectState, obs: Observation) -> ObjectState:
        # The streams pass `obj` moved to a target pose; its pivot is perceived where it is now.
        try:
            return obs.object(obj.name)
        except KeyError:
            return obj

    def pick_positions(self, obj, obs, *, rng):
        seen = self._seen(obj, obs)
        frame_xy, frame_yaw = obj.pose.xy, obj.pose.yaw
        for dx, dy, dyaw in self._draws(seen, "pickup", rng):
            yield planar_to_world(AgentPose(float(dx), float(dy), float(dyaw)), frame_xy, frame_yaw)

    def drop_positions(self, obj, target, obs, *, rng):
        # Heights are clamped into the hand's public range, not redrawn: the training types'
        # dz are those of their own sizes, and a neighbour's lowest release may be just out of
        # reach for this one.
        seen = self._seen(obj, obs)
        frame_xy, frame_yaw = target.xy, target.yaw
        lo, hi = self.world.min_hand_height, self.world.max_hand_height
        for dx, dy, dyaw, dz in self._draws(seen, "drop", rng):
            hand_height = min(max(target.z + float(dz), lo), hi)
            agent = planar_to_world(AgentPose(float(dx), float(dy), float(dyaw)), frame_xy, frame_yaw)
            yield agent, hand_height
