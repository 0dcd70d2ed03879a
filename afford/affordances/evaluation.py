"""Held-out success of a sampler: one draw per trial, executed in an empty room.

Each trial draws a random pose on the floor (random yaw unless fixed): where the object is
(pickup) or where it should come to rest (drop). The action's learning part (afford/actions/)
then lets the sampler propose once from the perceived Observation and says whether it worked.

Trials use generators derived with purpose "evaluate", so they never reuse the training draws,
and the same (seed, type, action) gives the same targets and release noise for every sampler:
the comparison between samplers is paired.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from afford.actions import LearningRoom, learning
from afford.actions.room import OBJECT, WALL_MARGIN, central_half_width, subject_kind
from afford.affordances.base import AffordanceSampler
from afford.affordances.collection import generator_for, room_world
from afford.affordances.model import AffordanceModel
from afford.config import Catalogue, WorldConfig
from afford.geometry.poses import Pose


@dataclass(frozen=True)
class HeldOut:
    sampler: str
    object_type: str
    action: str
    successes: int
    trials: int
    simulated: int = 0  # trials that ran physics (a sampler that cannot do the action runs none)

    @property
    def rate(self) -> float:
        return self.successes / self.trials if self.trials else 0.0

    @property
    def stderr(self) -> float:
        r = self.rate
        return math.sqrt(r * (1 - r) / self.trials) if self.trials else 0.0


def held_out_success(
    sampler: AffordanceSampler,
    catalogue: Catalogue,
    object_type: str,
    action: str,
    *,
    trials: int,
    seed: int,
    world: WorldConfig | None = None,
    yaw: float | None = None,
    purpose: str = "evaluate",
    on_trial: Callable[[bool], None] | None = None,
    part=None,
) -> HeldOut:
    """Success rate of `sampler` over `trials` fresh trials (`yaw` fixes the object's or the
    target's yaw; None draws it uniformly). `purpose` names the stream of trials: "evaluate" for
    reported rates, "select" for choosing a bandwidth, so the two never share a trial.
    `on_trial(success)` is called after each simulated trial. `part` replaces the action's
    learning part (e.g. drop's under another success rule)."""
    world = world or WorldConfig()
    part = part if part is not None else learning(action)
    kind = subject_kind(catalogue, object_type)
    world_rng, scene_rng, sampler_rng = generator_for(seed, object_type, action, purpose).spawn(3)
    a = central_half_width(world, WALL_MARGIN)
    wins = simulated = 0
    with room_world(catalogue, object_type, world, rng=world_rng) as w:
        room = LearningRoom(w, kind, world, OBJECT)
        for _ in range(trials):
            x, y = scene_rng.uniform(-a, a, size=2)
            theta = scene_rng.uniform(-math.pi, math.pi) if yaw is None else float(yaw)
            if hasattr(part, "place"):  # a part whose subject stays put (a cabinet) readies the room
                pose = None
                obs, obj = part.place(room)
            else:
                pose = Pose.from_xyz_yaw(x, y, room.half_z, theta)
                w.set_object_pose(OBJECT, pose)
                obs = w.perceive()
                obj = obs.object(OBJECT)
            if sampler.can(obj, action):
                ok = bool(part.trial(room, sampler, obj, pose, obs, rng=sampler_rng))
                wins += ok
                simulated += 1
                if on_trial is not None:
                    on_trial(ok)
    return HeldOut(getattr(sampler, "name", type(sampler).__name__), object_type, action, wins, trials,
                   simulated)


class SuccessScorer:
    """A candidate model -> the learned sampler's success rate on `trials` validation trials
    (purpose "select": disjoint from the trials the reported rates use).

    It keeps what every call cost and saw: `simulated` (trials that ran physics, for the
    interaction budget), and each trial's drawn parameters and outcome (`draws`, `outcomes`),
    which refinement reuses."""

    def __init__(self, catalogue: Catalogue, object_type: str, action: str, *, trials: int,
                 seed: int, world: WorldConfig | None = None, purpose: str = "select", part=None):
        self.catalogue, self.object_type, self.action = catalogue, object_type, action
        self.trials, self.seed, self.world = int(trials), int(seed), world or WorldConfig()
        self.purpose, self.part = purpose, part
        self.simulated = 0
        self.draws: list[np.ndarray] = []
        self.outcomes: list[bool] = []

    def __call__(self, model: AffordanceModel) -> float:
        from afford.affordances.learned import LearnedSampler

        last: list[np.ndarray] = []

        def drawn(row: np.ndarray) -> None:
            last[:] = [np.array(row, dtype=float)]

        def tried(ok: bool) -> None:
            if last:
                self.draws.append(last[0])
                self.outcomes.append(ok)

        sampler = LearnedSampler({(self.object_type, self.action): model}, self.world, on_draw=drawn)
        result = held_out_success(
            sampler, self.catalogue, self.object_type, self.action, trials=self.trials,
            seed=self.seed, world=self.world, purpose=self.purpose, on_trial=tried, part=self.part,
        )
        self.simulated += result.simulated
        return result.rate

    def labelled(self) -> tuple[np.ndarray, np.ndarray]:
        """Every validation trial's drawn parameters (n, d) and whether it succeeded (n,)."""
        from afford.affordances.spaces import SPACES

        x = np.array(self.draws, dtype=float).reshape(-1, SPACES[self.action].dimension)
        return x, np.array(self.outcomes, dtype=bool)

    def successful_draws(self) -> np.ndarray:
        """The parameters of every validation trial that succeeded, (n, d)."""
        from afford.affordances.spaces import SPACES

        ok = [d for d, o in zip(self.draws, self.outcomes, strict=True) if o]
        return np.array(ok, dtype=float).reshape(-1, SPACES[self.action].dimension)


def success_scorer(
    catalogue: Catalogue,
    object_type: str,
    action: str,
    *,
    trials: int,
    seed: int,
    world: WorldConfig | None = None,
    part=None,
) -> SuccessScorer:
    """See :class:`SuccessScorer`."""
    return SuccessScorer(catalogue, object_type, action, trials=trials, seed=seed, world=world,
                         part=part)
