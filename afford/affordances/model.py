"""An affordance model: one KDE per (object type, action), fitted on successful parameters.

The KDE is refitted from the stored successes and bandwidth factor when the model is used, which
is deterministic, so model files (afford.affordances.files) hold no pickled object.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field, replace
from enum import Enum
from functools import cached_property

import numpy as np

from afford import __version__
from afford.actions.drop import object_features, object_params
from afford.affordances.careful import HeldOffset
from afford.affordances.classifier import SuccessClassifier
from afford.affordances.kde import (
    AffordanceKDE,
    BandwidthSelection,
    dense_core,
    min_points,
    select_bandwidth,
)
from afford.affordances.spaces import SPACES, ActionSpace, success_rule
from afford.config import Catalogue, ConfigError, WorldConfig
from afford.lru import LRUCache

KDES_CACHED = 128  # fitted KDEs kept across model objects (see AffordanceModel.kde)
_KDES: LRUCache[AffordanceKDE] = LRUCache(KDES_CACHED)


class ModelError(ConfigError):
    """An affordance model file is missing, corrupt or stale."""


class ModelStatus(Enum):
    POSSIBLE = "possible"
    IMPOSSIBLE = "impossible"  # too few successes (< d + 2) to fit: the action cannot be done


def _digest(obj) -> str:
    blob = json.dumps(obj, sort_keys=True).encode()
    return hashlib.sha256(blob).hexdigest()[:16]


def type_digest(catalogue: Catalogue, object_type: str) -> str:
    kind = catalogue.objects.get(object_type) or catalogue.cabinets[object_type]  # open/close: cabinets
    return _digest(kind.model_dump(mode="json"))


def world_digest(world: WorldConfig) -> str:
    return _digest(world.model_dump(mode="json"))


def kde_features(space: ActionSpace, params: np.ndarray, held_offset: HeldOffset | None) -> np.ndarray:
    """A model's parameters -> its KDE's features: the held object's frame through `held_offset`
    (drop, afford.actions.drop.object_features), else the action space's own map."""
    if held_offset is not None:
        return object_features(params, held_offset)
    return space.to_features(params)


@dataclass(frozen=True, eq=False)
class AffordanceModel:
    object_type: str
    action: str
    status: ModelStatus
    successes: np.ndarray  # (n, d) in SPACES[action]'s frame
    attempts: int
    bandwidth: BandwidthSelection | None
    seed: int
    catalogue_hash: str
    type_hash: str
    world_hash: str
    proposal: Mapping[str, object] = field(default_factory=dict)
    version: str = __version__
    budget: Mapping[str, int] = field(default_factory=dict)
    """Simulated trials spent learning this model, by purpose ("collection", "selection", ...).
    Every trial that ran physics to fit, choose or refine the model is counted here."""
    refinement: str = "none"
    """How the successes were chosen: after selection (see learning.py), or "core <q>" (the
    lowest-density fraction q of the collection's successes left out before fitting; fit_model)."""
    collection_successes: int | None = None  # successes among the attempts (None: = the points)
    sharpen: int = 1
    """Each sample is the densest of `sharpen` KDE draws (1: plain KDE sampling). The draws of a
    density of successes scatter as much as the landings did; sharpening moves them toward its
    modes, where the landings were most consistent."""
    ranker: str = "density"
    """What picks the kept one of `sharpen` draws: "density" (the KDE's own, the densest) or
    "classifier" (the most likely to succeed by `classifier`, afford.affordances.classifier)."""
    classifier: SuccessClassifier | None = None
    success_rule: str = ""
    """What its collection counted as a success (the action's learning part's rule, e.g. drop's
    "on-target"); "" means the action's current rule (afford.affordances.spaces.success_rule)."""

    held_offset: HeldOffset | None = None
    """Drop only: where the object sat in the hand in its collection (perceived). When set, the KDE
    is over where the *object* is at release relative to the target (afford.actions.drop.
    object_features), and a draw becomes an agent pose and hand height through the offset
    perceived when it is used (careful's, afford.affordances.careful); None: the space's own
    features (the hand point)."""

    mode: ModeSelection | None = None
    """Draws moved to the mode their mean shift climbs to (AffordanceKDE.toward_mode), with the
    kernel factor `mode.factor`, after sharpening; None: draws used as drawn (every model before
    the fourth pass). See learning.moded for how it is chosen."""

    def __post_init__(self) -> None:
        if not self.success_rule:
            object.__setattr__(self, "success_rule", success_rule(self.action))

    @property
    def interactions(self) -> int:
        """The interaction budget: every simulated trial this model cost (at least its
        collection attempts)."""
        return int(sum(self.budget.values())) if self.budget else self.attempts

    @property
    def space(self) -> ActionSpace:
        return SPACES[self.action]

    @property
    def n_successes(self) -> int:
        return int(self.successes.shape[0])

    @property
    def success_rate(self) -> float:
        n = self.n_successes if self.collection_successes is None else self.collection_successes
        return n / self.attempts if self.attempts else 0.0

    @property
    def possible(self) -> bool:
        return self.status is ModelStatus.POSSIBLE

    def features(self, params: np.ndarray) -> np.ndarray:
        """Parameters -> the KDE's features (the object frame if `held_offset` is set)."""
        return kde_features(self.space, params, self.held_offset)

    def params(self, features: np.ndarray, offset: HeldOffset | None = None) -> np.ndarray:
        """The KDE's features -> parameters, through `offset` (default: the collection's) when
        the model is in the object frame."""
        if self.held_offset is not None:
            return object_params(features, offset if offset is not None else self.held_offset)
        return self.space.from_features(features)

    @cached_property
    def kde(self) -> AffordanceKDE:
        """The KDE fitted on the successes' features, shared by every model object on the same
        features and factor. Why: the planner benchmark loads its models afresh per episode, so
        each model object is new, and fitting (gaussian_kde, Cholesky, whitening) was ~2 ms of a
        Task 3 learned solve. The fit is a deterministic function of the key (the features'
        bytes, which components are angles, the factor) and a KDE changes no state of its own
        but deterministic caches, so sharing it changes no draw (tests/affordances/test_speed_draws.py)."""
        if not self.possible or self.bandwidth is None:
            raise ModelError(f"{self.object_type}.{self.action}: the action is impossible; no KDE")
        features = self.features(self.successes)
        angular, factor = tuple(bool(a) for a in self.space.angular), float(self.bandwidth.factor)
        key = (features.shape, features.dtype.str, features.tobytes(), angular, factor)
        return _KDES.get(key, lambda: AffordanceKDE(features, angular, factor))

    def sample(self, n: int, *, rng: np.random.Generator, offset: HeldOffset | None = None) -> np.ndarray:
        """n parameter vectors, shape (n, d), in the action's frame (each the densest of
        `sharpen` draws); an object-frame drop model converts them through `offset` (the held
        offset perceived now; default: its collection's)."""
        return self.params(self._refine(self._raw_draws(n, rng)), offset)

    def draws(self, n: int, *, rng: np.random.Generator,
              offset: HeldOffset | None = None) -> Iterator[np.ndarray]:
        """The rows of :meth:`sample` (n, rng, offset alike) one at a time, each refined
        (densest-of-k, mode) only when it is asked for: the generator is left where sample()
        leaves it, so the values are sample()'s, but a caller that uses one row of a batch (a
        validation trial drops once) does not pay the density of the batch's other n-1 x k draws."""
        raw = self._raw_draws(n, rng)
        for i in range(n):
            yield self.params(self._refine(raw[i:i + 1]), offset)[0]

    def _raw_draws(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """n x k KDE draws, shape (n, k, d): all of a batch's draws from the generator at once."""
        k = max(1, int(self.sharpen))
        return self.kde.sample(n * k, rng=rng).reshape(n, k, -1)

    def _refine(self, raw: np.ndarray) -> np.ndarray:
        """(n, k, d) draws -> (n, d): the densest (or most likely to succeed) of each row's k,
        moved toward its mode if the model says so."""
        n, k, d = raw.shape
        draws = raw[:, 0]
        if k > 1:
            flat = raw.reshape(n * k, d)
            if self.ranker == "classifier" and self.classifier is not None:
                score = self.classifier.logit(self.params(flat)).reshape(n, k)
            else:
                score = self.kde.logpdf(flat).reshape(n, k)
            draws = raw[np.arange(n), np.argmax(score, axis=1)]
        if self.mode is not None and self.mode.factor > 0.0:
            draws = self.kde.toward_mode(draws, factor=self.mode.factor)
        return draws

    def with_bandwidth(self, bandwidth: BandwidthSelection) -> AffordanceModel:
        return replace(self, bandwidth=bandwidth)

    def with_budget(self, **trials: int) -> AffordanceModel:
        return replace(self, budget={**self.budget, **{k: int(v) for k, v in trials.items()}})


@dataclass(frozen=True)
class ModeSelection:
    """How far a model's draws are moved toward their modes: the mean shift's kernel `factor`
    (`multiplier` x Scott's factor for the model's points; 0: not moved), chosen among
    `multipliers` by the validation success rates `scores` on `trials` trials each."""

    multiplier: float
    factor: float
    multipliers: tuple[float, ...] = ()
    scores: tuple[float, ...] = ()
    trials: int = 0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.factor) and self.factor >= 0.0):
            raise ValueError(f"the mean shift's kernel factor must be >= 0, got {self.factor}")

    def to_json(self) -> dict:
        return {"multiplier": self.multiplier, "factor": self.factor,
                "multipliers": list(self.multipliers), "scores": list(self.scores),
                "trials": self.trials}

    @classmethod
    def from_json(cls, data: Mapping) -> ModeSelection:
        return cls(float(data["multiplier"]), float(data["factor"]),
                   tuple(float(m) for m in data["multipliers"]),
                   tuple(float(s) for s in data["scores"]), int(data["trials"]))


def fit_model(
    object_type: str,
    action: str,
    successes: np.ndarray,
    attempts: int,
    *,
    seed: int,
    catalogue: Catalogue,
    world: WorldConfig,
    proposal: Mapping[str, object] | None = None,
    scorer: Callable[[AffordanceModel], float] | None = None,
    scorer_name: str = "validation success rate",
    multipliers: Sequence[float] | None = None,
    rule: str | None = None,
    held_offset: HeldOffset | None = None,
    core: float = 0.0,
) -> AffordanceModel:
    """Fit the KDE of one (type, action) on its successful parameter vectors.

    The bandwidth is chosen by k-fold held-out log-likelihood, or, given `scorer` (a candidate
    model -> its measured success rate), by that rate; see ``kde.select_bandwidth``. `rule`
    names the success rule the successes were collected under (default: the action's current);
    `held_offset` (drop) fits the KDE in the held object's frame (see AffordanceModel.held_offset).
    `core` > 0 leaves out that fraction of the successes whose density (in the KDE's features, at
    Scott's factor) is lowest before the bandwidth is chosen and the KDE fitted (kde.dense_core):
    chosen from the collection alone, so it costs no trial.
    """
    space = SPACES[action]
    held_offset = held_offset if action == "drop" else None
    successes = np.asarray(successes, dtype=float).reshape(-1, space.dimension)
    collected = successes.shape[0]
    if core > 0.0 and collected >= min_points(space.dimension):
        features = kde_features(space, successes, held_offset)
        successes = successes[dense_core(features, space.angular, core)]
    possible = successes.shape[0] >= min_points(space.dimension)
    model = AffordanceModel(
        object_type=object_type,
        action=action,
        status=ModelStatus.POSSIBLE if possible else ModelStatus.IMPOSSIBLE,
        successes=successes,
        attempts=int(attempts),
        bandwidth=None,
        seed=int(seed),
        catalogue_hash=catalogue.digest(),
        type_hash=type_digest(catalogue, object_type),
        world_hash=world_digest(world),
        proposal=dict(proposal or {}),
        budget={"collection": int(attempts)},
        success_rule=rule or "",
        held_offset=held_offset,
        refinement=f"core {core:g}" if core > 0.0 else "none",
        collection_successes=collected if successes.shape[0] != collected else None,
    )
    if not possible:
        return model
    kwargs = {} if multipliers is None else {"multipliers": tuple(multipliers)}
    if scorer is not None:
        def success(factor: float) -> float:
            trial = BandwidthSelection(factor, math.nan, math.nan, "candidate", (), ())
            return scorer(model.with_bandwidth(trial))

        kwargs.update(success=success, success_name=scorer_name)
    features = model.features(successes)
    return model.with_bandwidth(select_bandwidth(features, space.angular, **kwargs))
