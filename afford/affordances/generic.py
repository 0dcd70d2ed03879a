"""The generic affordance model: one per action over many object types, conditioned on what
perception gives.

An object is described by :func:`perceived_features` of its ObjectState only: its box's half
extents, its shape class and its perceived pivot (AI2-Thor's metadata ``position``, expressed in
the object's own frame). Never the type's name, the catalogue's grip, mass, centre of mass or
mesh: a type no model saw gets the same treatment as any other.

The model is a mixture of the training types' KDEs (their successes, each type's kernel a
multiple of Scott's factor), weighted by how close each type's features are to the queried
object's and by how little its landings scatter: w_t = exp(-|(f_t - f) / s|^2 / (2 h^2)) *
spread_t^-c, with s each feature's spread over the training types, h = `feature_bandwidth` and
c = `concentration` (both chosen by leave-one-type-out validation, :func:`select_options`). Sampling picks a type by weight, one of its successes
at random and adds its kernel's noise; angles are wrapped. Like the per-type model, each draw is
the densest of `sharpen` such draws under the mixture's own density (DEFAULT_SHARPEN), and the
mixture lives in the action space's feature frame (`space.to_features`, the drop's hand point;
`frame="params"` keeps the first pass's agent-position frame). Then each draw climbs the object's
mixture density by mean shift (`mode`, :meth:`GenericModel.toward_mode`), as the per-type models'
mode stage does. :func:`adapted` adds a new object's own attempts to the mixture. Files: ``generic/<action>.npz``
(the successes, their type index and the types' features) + ``.json``; no pickle.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from afford.actions import AFFORDANCES
from afford.affordances.kde import MODE_STEPS, SPREAD_FLOOR, circular_mean, min_points, scott_factor
from afford.affordances.model import ModelError
from afford.affordances.spaces import SPACES
from afford.geometry.poses import wrap_angle
from afford.scene import ObjectState

FEATURES = ("half_x", "half_y", "half_z", "shape_box", "shape_cylinder", "shape_mesh",
            "pivot_x", "pivot_y", "pivot_z")
SHAPES = ("box", "cylinder", "mesh")
FEATURE_BANDWIDTH = 16.0
"""Chosen, with DEFAULT_CONCENTRATION, by leave-one-type-out validation on the 18 catalogue types
(:func:`select_options`, 30 trials a candidate and type, seed 0: 0.459 of 540 validation drops
against 0.341 for the first passes' 0.5; docs/generalization.md, 2026-12-20). At 16 the types are
weighted nearly alike: pooling beat copying the nearest type in perceived features."""
OLD_OPTIONS = {"feature_bandwidth": 0.5, "concentration": 0.0, "mode": 0.0}  # the defaults before 2026-12-20
KERNEL_MULTIPLIER = 0.3  # of each type's Scott factor: the per-type models' usual choice
DEFAULT_SHARPEN = 32  # densest of 32 mixture draws (docs/generalization.md: the numbers that chose it)
DEFAULT_FRAME = "features"
DEFAULT_CONCENTRATION = 2.0
DEFAULT_LOW_RELEASE = 1.0
DEFAULT_MODE = 2.0
"""The mean-shift kernel of each draw (a multiple of each type's Scott factor on its data's
covariance; 0: draws used as drawn, the model before 2026-12-20, variant `generic-m0`; see
:meth:`GenericModel.toward_mode`). Chosen by leave-one-type-out validation on the 18 catalogue
types (the mode stage of :func:`select_options`, 30 trials a candidate and type, seed 0: 0.459 /
0.485 / 0.487 of 540 validation drops for kernels 0 / 1 / 2; docs/generalization.md)."""
MODE_CANDIDATES: tuple[dict, ...] = ({"mode": 0.0}, {"mode": 1.0}, {"mode": 2.0})
"""The mean-shift kernels :func:`select_options` chooses among for the mode stage (as the per-type
models' learning.MODE_CANDIDATES): the first (no shift) wins ties."""
FRAMES = ("features", "params")
GENERIC_FORMAT = "afford-generic-affordance-model/2"
GENERIC_DIR = "generic"
PIVOT_RELATIVE = frozenset({"drop"})
"""Actions whose (dx, dy) are learned relative to the perceived pivot: the hand's canonical hold
puts a dropped object's centre at R(dyaw) @ pivot_xy from where a centre-held one would be, so
the model keeps only the rest (the landing's dynamics) and adds the queried object's pivot back.
This is what lets one model serve objects gripped far from their centre."""


def pivot_shift(params: np.ndarray, pivot_xy: np.ndarray) -> np.ndarray:
    """R(dyaw) @ pivot_xy for each row (dx, dy, dyaw, ...): the part of (dx, dy) the pivot makes."""
    c, s = np.cos(params[:, 2]), np.sin(params[:, 2])
    px, py = np.broadcast_to(pivot_xy[..., 0], c.shape), np.broadcast_to(pivot_xy[..., 1], c.shape)
    return np.stack([c * px - s * py, s * px + c * py], axis=1)


PIVOT = slice(6, 8)  # pivot_x, pivot_y in FEATURES
HALF_Z = FEATURES.index("half_z")
RELEASES = ("centre", "support")
DEFAULT_RELEASE = "centre"
"""How the generic drop model keeps a success's release height. "centre": dz as learned, the hand
height above the resting centre of the object that made it (so a type's dz carries its own
size: a taller object's lowest release is a larger dz, and a shorter object drawing it releases
higher than its own lowest); "support": dz + the type's perceived half height, the hand's height
above the support, given back to the queried object as that height minus its own half height."""


def stored(action: str, x: np.ndarray, features: np.ndarray, release: str = DEFAULT_RELEASE) -> np.ndarray:
    """A type's successes (n, d), in the action's parameters, as the model keeps them: for the
    drop (PIVOT_RELATIVE) (dx, dy) minus the part the type's pivot makes and, with `release`
    "support", dz + its half height (RELEASES). :func:`restored` is the inverse."""
    x = np.array(x, dtype=float)
    f = np.asarray(features, dtype=float)
    if action in PIVOT_RELATIVE:
        x[:, :2] -= pivot_shift(x, f[PIVOT])
        if release == "support":
            x[:, SPACES[action].params.index("dz")] += f[HALF_Z]
    return x


def restored(action: str, x: np.ndarray, features: np.ndarray, release: str = DEFAULT_RELEASE) -> np.ndarray:
    """The inverse of :func:`stored` for the queried object's `features` (rows in the frame the
    model draws in: its first two columns the pivot's, dz the last)."""
    x = np.array(x, dtype=float)
    f = np.asarray(features, dtype=float)
    if action in PIVOT_RELATIVE:
        x[:, :2] += pivot_shift(x, f[PIVOT])
        if release == "support":
            x[:, SPACES[action].params.index("dz")] -= f[HALF_Z]
    return x


def perceived_features(obj: ObjectState) -> np.ndarray:
    """The features of a perceived object (see FEATURES), from its ObjectState alone."""
    half = np.asarray(obj.half_extents, dtype=float)
    shape = np.array([float(obj.shape == s) for s in SHAPES])
    if obj.pivot is None:
        pivot = np.zeros(3)
    else:
        d = np.asarray(obj.pivot, dtype=float) - np.asarray(obj.pose.position, dtype=float)
        pivot = obj.pose.rotation().T @ d
    return np.concatenate([half, shape, pivot])


@dataclass(frozen=True, eq=False)
class GenericModel:
    action: str
    types: tuple[str, ...]  # the training types, in order
    type_features: np.ndarray  # (T, len(FEATURES))
    params: np.ndarray  # (N, d): every training type's successes (PIVOT_RELATIVE: minus the pivot's part)
    type_index: np.ndarray  # (N,) int: which type each row is
    seed: int = 0
    budget: Mapping[str, int] = field(default_factory=dict)
    sharpen: int = DEFAULT_SHARPEN  # each draw the densest of this many mixture draws
    frame: str = DEFAULT_FRAME  # "features": params mapped by space.to_features; "params": as stored
    feature_bandwidth: float = FEATURE_BANDWIDTH
    kernel_multiplier: float = KERNEL_MULTIPLIER
    concentration: float = DEFAULT_CONCENTRATION  # weight x spread**-concentration (see `spreads`)
    low_release: float = DEFAULT_LOW_RELEASE  # the fraction of each type's lowest releases fitted
    selection: Mapping[str, object] | None = None  # how the options were chosen (select_options)
    mode: float = DEFAULT_MODE  # mean-shift kernel (x each type's Scott factor); 0: none
    mode_selection: Mapping[str, object] | None = None  # how `mode` was chosen (select_options)
    own: float = 0.0  # > 0: the last type is the queried object's own trials, this share of weight (adapted)
    release: str = DEFAULT_RELEASE  # how the drop's release heights are kept (RELEASES, `stored`)
    feature_scale: np.ndarray | None = None
    """Each feature's spread the weights' distances divide by; None: over `type_features`. An
    adapted model keeps its prior's, so adding the object's own row does not move the training
    types' weights (see :func:`adapted`)."""

    def __post_init__(self):
        if self.frame not in FRAMES:
            raise ValueError(f"unknown generic frame {self.frame!r} (choose from: {', '.join(FRAMES)})")
        if int(self.sharpen) < 1 or self.feature_bandwidth <= 0 or self.kernel_multiplier <= 0:
            raise ValueError("sharpen must be >= 1 and the bandwidths positive")
        if self.concentration < 0 or not 0 < self.low_release <= 1:
            raise ValueError("concentration must be >= 0 and low_release in (0, 1]")
        if self.release not in RELEASES:
            raise ValueError(f"unknown release {self.release!r} (choose from: {', '.join(RELEASES)})")
        if not 0 <= self.own < 1:
            raise ValueError(f"the own trials' weight must be in [0, 1), got {self.own}")
        if not (math.isfinite(self.mode) and self.mode >= 0):
            raise ValueError(f"the mean shift's kernel must be >= 0 (0: none), got {self.mode}")

    @property
    def space(self):
        return SPACES[self.action]

    def _fitted(self) -> np.ndarray:
        """The rows the mixture is over: `params` in the model's frame (cached)."""
        x = self.__dict__.get("_x")
        if x is None:
            x = self.space.to_features(self.params) if self.frame == "features" else np.array(self.params)
            object.__setattr__(self, "_x", x)
        return x

    @property
    def interactions(self) -> int:
        return int(sum(self.budget.values()))

    def _scale(self) -> np.ndarray:
        if self.feature_scale is not None:
            return np.asarray(self.feature_scale, dtype=float)
        s = self.type_features.std(axis=0)
        return np.where(s > 1e-9, s, 1.0)

    def spreads(self) -> np.ndarray:
        """Per type: the RMS scatter (m) of its successes' first two coordinates in the model's
        frame (for the drop, the hand point relative to where the object came to rest). A type
        whose landings scatter little is one whose fall is predictable from the hand alone."""
        out = self.__dict__.get("_spreads")  # cached: weights() asks on every sample call
        if out is None:
            x = self._fitted()[:, :2]
            out = np.maximum([math.sqrt(float(np.sum(x[rows].var(axis=0)))) for rows in self._rows()], 1e-3)
            object.__setattr__(self, "_spreads", out)
        return out

    def weights(self, features: np.ndarray) -> np.ndarray:
        """The mixture weight of each training type for an object with `features`: closeness in
        features, times spread**-concentration (concentration > 0 leans on the types whose
        landings are predictable when the features do not single one out)."""
        others = slice(0, len(self.types) - 1) if self.own else slice(None)
        z = (self.type_features[others] - np.asarray(features, dtype=float)) / self._scale()
        logw = -0.5 * np.sum(z * z, axis=1) / self.feature_bandwidth**2
        if self.concentration:
            logw = logw - self.concentration * np.log(self.spreads()[others])
        w = np.exp(logw - logw.max())
        w = w / w.sum()
        return np.r_[w * (1.0 - self.own), self.own] if self.own else w

    def _kernels(self) -> list[np.ndarray]:
        """Per type: the Cholesky factor of its kernel covariance (angles about their mean)."""
        chol = self.__dict__.get("_chol")
        if chol is not None:
            return chol
        chol = []
        for t in range(len(self.types)):
            x = self._centred(t)
            n, d = x.shape
            cov = self._covariance(t) + 1e-10 * np.eye(d)
            cov *= (self.kernel_multiplier * scott_factor(n, d)) ** 2
            chol.append(np.linalg.cholesky(cov))
        object.__setattr__(self, "_chol", chol)
        return chol

    def _centred(self, t: int) -> np.ndarray:
        """Type t's rows in the model's frame, angles about their circular mean."""
        x = np.array(self._fitted()[self.type_index == t], dtype=float)
        for i in np.flatnonzero(np.array(self.space.angular)):
            x[:, i] = wrap_angle(x[:, i] - circular_mean(x[:, i]))
        return x

    def _covariance(self, t: int) -> np.ndarray:
        """Type t's data covariance; for a type of fewer than min_points rows (an adapted model's
        own trials, k = 10 gives a few successes), the mean of the other types' covariances: too
        few points say where, not how widely."""
        x = self._centred(t)
        if x.shape[0] >= min_points(x.shape[1]):
            return np.atleast_2d(np.cov(x.T))
        full = [u for u in range(len(self.types)) if np.sum(self.type_index == u) >= min_points(x.shape[1])]
        return np.mean([np.atleast_2d(np.cov(self._centred(u).T)) for u in full], axis=0)

    def _rows(self) -> list[np.ndarray]:
        """Per type: the indices of its rows (cached)."""
        rows = self.__dict__.get("_type_rows")
        if rows is None:
            rows = [np.flatnonzero(self.type_index == t) for t in range(len(self.types))]
            object.__setattr__(self, "_type_rows", rows)
        return rows

    def _inverse_kernels(self) -> list[np.ndarray]:
        """Per type: the inverse of its kernel's Cholesky factor (cached)."""
        inv = self.__dict__.get("_chol_inv")
        if inv is None:
            inv = [np.linalg.inv(c) for c in self._kernels()]
            object.__setattr__(self, "_chol_inv", inv)
        return inv

    def _mixture_draws(self, weights: np.ndarray, n: int, rng: np.random.Generator) -> np.ndarray:
        chol, x, by_type = self._kernels(), self._fitted(), self._rows()
        types = rng.choice(len(self.types), size=n, p=weights)
        out = np.empty((n, x.shape[1]))
        for k, t in enumerate(types):
            rows = by_type[t]
            row = x[rows[int(rng.integers(rows.size))]]
            out[k] = row + chol[t] @ rng.standard_normal(row.size)
        angular = np.array(self.space.angular)
        out[:, angular] = wrap_angle(out[:, angular])
        return out

    def log_density(self, features: np.ndarray, z: np.ndarray) -> np.ndarray:
        """The mixture's log density (up to a constant) at rows z of the model's frame, for an
        object with `features`; angular differences are wrapped."""
        w = self.weights(features)
        chol, x = self._kernels(), self._fitted()
        angular = np.array(self.space.angular)
        z = np.atleast_2d(np.asarray(z, dtype=float))
        terms = np.full((len(self.types), z.shape[0]), -np.inf)
        rows = self._rows()
        for t in np.flatnonzero(w > 1e-12):
            diff = z[:, None, :] - x[rows[t]][None, :, :]
            diff[..., angular] = wrap_angle(diff[..., angular])
            # L^-1 diff as a product with the triangular inverse: np.linalg.solve on the whole
            # (draws x points) block was 85% of a generic held-out trial's time
            u = diff @ self._inverse_kernels()[t].T
            logk = -0.5 * np.sum(u * u, axis=-1) - np.sum(np.log(np.diag(chol[t])))
            top = logk.max(axis=1)
            terms[t] = np.log(w[t]) + top + np.log(np.mean(np.exp(logk - top[:, None]), axis=1))
        top = terms.max(axis=0)
        return top + np.log(np.sum(np.exp(terms - top), axis=0))

    def _mode_kernels(self, multiplier: float) -> list[tuple[np.ndarray, np.ndarray, float]]:
        """Per type: (its live components, the inverse Cholesky factor of its mean-shift kernel
        on them, that kernel's log determinant / 2): the type's data covariance x (multiplier x
        Scott's factor)^2, as AffordanceKDE.toward_mode makes it. A component with no spread in a
        type's data (the drop's dz: one release height per type) takes no part in its distances."""
        cache = self.__dict__.setdefault("_mode_kernels_by", {})
        if multiplier in cache:
            return cache[multiplier]
        angular = np.array(self.space.angular)
        out = []
        for t, rows in enumerate(self._rows()):
            n, d = rows.size, len(angular)
            cov = self._covariance(t)
            live = np.sqrt(np.clip(np.diag(cov), 0.0, None)) > SPREAD_FLOOR
            factor = multiplier * scott_factor(n, d)
            sub = cov[np.ix_(live, live)] * factor**2
            try:
                chol = np.linalg.cholesky(sub)
            except np.linalg.LinAlgError:  # collinear components: their own spreads only
                chol = np.diag(np.sqrt(np.diag(sub)))
            out.append((live, np.linalg.inv(chol), float(np.sum(np.log(np.diag(chol))))))
        cache[multiplier] = out
        return out

    def toward_mode(self, features: np.ndarray, z: np.ndarray, *, steps: int = MODE_STEPS) -> np.ndarray:
        """Rows z of the model's frame, each moved by `steps` mean-shift iterations up the
        queried object's mixture density with the kernels of `mode` (:meth:`_mode_kernels`);
        angles wrapped. Deterministic: no draw.

        Why (as the per-type models' mode stage, docs/learning.md): a draw from a density of
        landings is a hand pose whose landing already scattered once by the release noise, and
        executing it scatters it again; the density's mode is where landings were most
        consistent. The density is the object's own mixture (its weights over the training
        types), so the shift follows the types it is close to, and pools them where they agree.
        Each step moves a row to the responsibility-weighted mean of the data points (the
        standard mean shift; with per-type kernels it climbs toward a mode, not exactly onto it).
        A component with no spread in any type's data is left as drawn."""
        z = np.array(np.atleast_2d(np.asarray(z, dtype=float)))
        if not self.mode:
            return z
        w = self.weights(features)
        x, rows = self._fitted(), self._rows()
        angular = np.array(self.space.angular)
        kernels = self._mode_kernels(float(self.mode))
        used = [t for t in np.flatnonzero(w > 1e-12)]
        # a component with no spread in any type (the drop's dz: each type's own release height)
        # keeps the draw's value: averaging it would hand one object the others' heights
        moving = np.any([kernels[t][0] for t in used], axis=0).astype(float)
        for _ in range(int(steps)):
            diffs, logks = [], []
            for t in used:
                live, inv, half_logdet = kernels[t]
                diff = x[rows[t]][None, :, :] - z[:, None, :]
                diff[..., angular] = wrap_angle(diff[..., angular])
                u = diff[..., live] @ inv.T
                logks.append(math.log(w[t] / rows[t].size) - half_logdet - 0.5 * np.sum(u * u, axis=-1))
                diffs.append(diff)
            logk = np.concatenate(logks, axis=1)
            a = np.exp(logk - logk.max(axis=1, keepdims=True))
            a /= a.sum(axis=1, keepdims=True)
            step = np.einsum("ij,ijk->ik", a, np.concatenate(diffs, axis=1))
            z = z + step * moving
            z[:, angular] = wrap_angle(z[:, angular])
            if np.max(np.abs(step)) < 1e-10:
                break
        return z

    def sample(self, features: np.ndarray, n: int, *, rng: np.random.Generator) -> np.ndarray:
        """n parameter vectors for an object with `features`, shape (n, d) (each the densest of
        `sharpen` mixture draws, then moved toward the mixture's mode if `mode` > 0)."""
        features = np.asarray(features, dtype=float)
        k = int(self.sharpen)
        out = self._mixture_draws(self.weights(features), n * k, rng)
        if k > 1:
            score = self.log_density(features, out).reshape(n, k)
            out = out.reshape(n, k, -1)[np.arange(n), np.argmax(score, axis=1)]
        out = restored(self.action, self.toward_mode(features, out), features, self.release)
        return self.space.from_features(out) if self.frame == "features" else out


def fit_generic(action: str, per_type: Mapping[str, tuple[np.ndarray, np.ndarray]], *, seed: int,
                budget: Mapping[str, int] | None = None, sharpen: int = DEFAULT_SHARPEN,
                frame: str = DEFAULT_FRAME, feature_bandwidth: float = FEATURE_BANDWIDTH,
                kernel_multiplier: float = KERNEL_MULTIPLIER,
                concentration: float = DEFAULT_CONCENTRATION, low_release: float = DEFAULT_LOW_RELEASE,
                selection: Mapping[str, object] | None = None, mode: float = DEFAULT_MODE,
                mode_selection: Mapping[str, object] | None = None,
                release: str = DEFAULT_RELEASE) -> GenericModel:
    """One generic model from `per_type`: type -> (its perceived features, its successes (n, d),
    in the action space's parameters, as Collection.successes() gives them). Types with too few
    successes for a kernel are left out (they teach nothing to draw). The stored `params` are the
    parameters with the pivot's part taken out (PIVOT_RELATIVE). `low_release` < 1 keeps only that
    fraction of each type's successes with the lowest release (dz; actions with no dz keep all):
    the mixture is then conditioned on low releases, where a fall has least time to scatter."""
    d = SPACES[action].dimension
    dz = SPACES[action].params.index("dz") if "dz" in SPACES[action].params else None
    kept = [(t, np.asarray(f, float), np.asarray(x, float).reshape(-1, d))
            for t, (f, x) in per_type.items()
            if np.asarray(x).reshape(-1, d).shape[0] >= min_points(d)]
    if dz is not None and low_release < 1:
        kept = [(t, f, _lowest(x, dz, low_release, min_points(d))) for t, f, x in kept]
    if not kept:
        raise ModelError(f"generic {action} model: no training type has {min_points(d)} successes")
    kept = [(t, f, stored(action, x, f, release)) for t, f, x in kept]
    return GenericModel(
        action=action,
        types=tuple(t for t, _, _ in kept),
        type_features=np.stack([f for _, f, _ in kept]),
        params=np.concatenate([x for _, _, x in kept]),
        type_index=np.concatenate([np.full(len(x), i, dtype=np.int64) for i, (_, _, x) in enumerate(kept)]),
        seed=int(seed),
        budget=dict(budget or {}),
        sharpen=int(sharpen),
        frame=frame,
        feature_bandwidth=float(feature_bandwidth),
        kernel_multiplier=float(kernel_multiplier),
        concentration=float(concentration),
        low_release=float(low_release),
        selection=selection,
        mode=float(mode),
        mode_selection=mode_selection,
        release=release,
    )


def _lowest(x: np.ndarray, column: int, fraction: float, least: int) -> np.ndarray:
    """The rows of `x` with the lowest `column`: ceil(fraction n) of them, at least `least`, in
    their original order (a stable choice: ties keep the earlier rows)."""
    k = min(len(x), max(least, math.ceil(fraction * len(x))))
    keep = np.sort(np.argsort(x[:, column], kind="stable")[:k])
    return x[keep]


ADAPT_PRIOR = 5.0
"""Pseudo-successes of the training types' mixture in an adapted model: the object's own s
successes get s / (s + ADAPT_PRIOR) of the weight. Fixed, not chosen on the unseen set."""
OWN = "(own trials)"  # the adapted model's name for the queried object's own trials


def adapted(model: GenericModel, features: np.ndarray, successes: np.ndarray, *,
            prior: float = ADAPT_PRIOR, trials: int = 0, rescale: bool = False) -> GenericModel:
    """The generic model adapted to one object from counted trials on it: their successes
    (`successes`, in the action space's parameters, from `trials` trials, e.g. a Collection's)
    become one more type of the mixture, with the object's perceived `features`, weighted s / (s + prior) whatever the
    feature distances (the generic model as a prior, the object's own landings as the evidence:
    its own topple direction, which perception does not show). The trials are added to the budget
    ("adapt"). With no success the model is returned as it is, but for the budget. In memory only:
    it serves the object it was adapted to.

    The training types' weights among themselves are the prior's: the features' spread their
    distances divide by stays the training types' (`feature_scale`). `rescale=True` is the model
    before 2026-12-20, whose spread was recomputed with the object's own row among the types'
    (so one more row, the queried object's, reshaped the prior it was supposed to keep)."""
    successes = np.asarray(successes, dtype=float).reshape(-1, model.space.dimension)
    budget = {**dict(model.budget), "adapt": int(trials)}
    if successes.shape[0] == 0:
        return replace(model, budget=budget)
    own = stored(model.action, successes, features, model.release)
    s = float(own.shape[0])
    return replace(model, types=(*model.types, OWN),
                   type_features=np.r_[model.type_features, np.asarray(features, dtype=float)[None]],
                   params=np.r_[model.params, own],
                   type_index=np.r_[model.type_index, np.full(own.shape[0], len(model.types), dtype=np.int64)],
                   budget=budget, own=s / (s + float(prior)),
                   feature_scale=None if rescale else model._scale())


def leave_one_out(types: Sequence[str]) -> list[tuple[str, tuple[str, ...]]]:
    """(held-out type, the training types without it) for every type, in order."""
    types = tuple(dict.fromkeys(types))
    if len(types) < 2:
        raise ValueError("leave-one-out needs at least two types")
    return [(t, tuple(u for u in types if u != t)) for t in types]


def generic_paths(models_dir: Path, action: str) -> tuple[Path, Path]:
    base = Path(models_dir) / GENERIC_DIR
    return base / f"{action}.npz", base / f"{action}.json"


def save_generic(model: GenericModel, models_dir: Path) -> tuple[Path, Path]:
    from afford.affordances.files import _write_npz

    npz, meta = generic_paths(models_dir, model.action)
    npz.parent.mkdir(parents=True, exist_ok=True)
    _write_npz(npz, {"params": model.params.astype(np.float64),
                     "type_index": model.type_index.astype(np.int64),
                     "type_features": model.type_features.astype(np.float64)})
    info = {
        "format": GENERIC_FORMAT, "action": model.action, "types": list(model.types),
        "features": list(FEATURES), "parameters": list(model.space.params),
        "feature_bandwidth": model.feature_bandwidth, "kernel_multiplier": model.kernel_multiplier,
        "pivot_relative": model.action in PIVOT_RELATIVE, "sharpen": int(model.sharpen),
        "frame": model.frame, "concentration": model.concentration,
        "low_release": model.low_release,
        **({"selection": model.selection} if model.selection is not None else {}),
        "mode": model.mode, "release": model.release,
        **({"mode_selection": model.mode_selection} if model.mode_selection is not None else {}),
        "points": int(model.params.shape[0]), "seed": model.seed,
        "budget": {k: int(v) for k, v in sorted(model.budget.items())},
        "interactions": model.interactions,
    }
    meta.write_text(json.dumps(info, sort_keys=True, indent=2) + "\n")
    return npz, meta


def read_generic(models_dir: Path, action: str) -> GenericModel:
    npz, meta_path = generic_paths(models_dir, action)
    for p in (meta_path, npz):
        if not p.is_file():
            raise ModelError(f"{p}: generic model missing; run `afford learn --generic --out {models_dir}`")
    try:
        meta = json.loads(meta_path.read_text())
        if meta.get("format") != GENERIC_FORMAT or meta["features"] != list(FEATURES):
            raise ModelError(f"{meta_path}: not a generic model of this afford (format, features)")
        with np.load(npz, allow_pickle=False) as data:
            params, index, feats = (np.array(data[k]) for k in ("params", "type_index", "type_features"))
    except (OSError, ValueError, KeyError, json.JSONDecodeError) as exc:
        raise ModelError(f"{meta_path}: corrupt generic model ({type(exc).__name__}: {exc})") from None
    if params.shape != (int(meta["points"]), SPACES[action].dimension) or not np.all(np.isfinite(params)):
        raise ModelError(f"{npz}: unexpected parameter array of shape {params.shape}")
    return GenericModel(action, tuple(meta["types"]), feats.astype(float), params.astype(float),
                        index.astype(np.int64), int(meta["seed"]),
                        {str(k): int(v) for k, v in meta["budget"].items()},
                        sharpen=int(meta["sharpen"]), frame=str(meta["frame"]),
                        feature_bandwidth=float(meta["feature_bandwidth"]),
                        kernel_multiplier=float(meta["kernel_multiplier"]),
                        concentration=float(meta.get("concentration", 0.0)),
                        low_release=float(meta.get("low_release", 1.0)),
                        selection=meta.get("selection"),
                        mode=float(meta.get("mode", 0.0)),  # files before the stage: draws as drawn
                        mode_selection=meta.get("mode_selection"),
                        release=str(meta.get("release", "centre")))  # files before it: dz as learned


def load_generic(models_dir: Path, actions: Sequence[str] | None = None) -> dict[str, GenericModel]:
    """The generic models in `models_dir` by action (every learned affordance of objects by default:
    open/close are learned per cabinet type only)."""
    objects = [a for a in SPACES if getattr(AFFORDANCES[a], "subject", "object") == "object"]
    return {a: read_generic(models_dir, a) for a in (actions if actions is not None else objects)}


def weight_entropy(model: GenericModel, features: np.ndarray) -> float:
    """exp(entropy) of the mixture weights: how many training types an object effectively uses."""
    w = model.weights(features)
    w = w[w > 0]
    return float(math.exp(-np.sum(w * np.log(w))))


SELECTION_CANDIDATES: tuple[dict, ...] = tuple(
    {"feature_bandwidth": fb, "concentration": c, "low_release": q}
    for q in (1.0, 0.25) for c in (0.0, 2.0) for fb in (0.5, 2.0, 16.0))
"""The options :func:`select_options` chooses among by leave-one-type-out validation: the feature
bandwidth (0.5 copies the nearest type; 16 weighs them nearly alike), the concentration weight
(0: closeness only; 2: also lean on the types whose landings scatter least) and the fraction of
each type's lowest releases fitted (1: all; 0.25: the lowest quarter). The first is the
model before selection (OLD_OPTIONS): it wins ties."""


STAGES = {"selection": "selection", "mode": "mode_selection"}
"""The selection stages: budget key -> the model's field that records the stage's table. The
options are chosen first (SELECTION_CANDIDATES, their fits at the default mean-shift kernel), then
the mean shift's kernel (MODE_CANDIDATES) on top of them, each by its own counted
leave-one-type-out trials."""


def selection_fits(action: str, per_type: Mapping[str, tuple[np.ndarray, np.ndarray]],
                   candidates: Sequence[Mapping[str, object]] = SELECTION_CANDIDATES, *, seed: int,
                   base: Mapping[str, object] | None = None) -> list[tuple[int, str, GenericModel]]:
    """The validation models of :func:`select_options`: (candidate index, held-out type, the model
    with `base`'s options and that candidate's fitted on every *other* type of `per_type`), for
    each candidate and each type. Whoever runs them measures each on its held-out type (counted
    trials)."""
    out = []
    for c, options in enumerate(candidates):
        for held, train in leave_one_out(list(per_type)):
            others = {t: per_type[t] for t in train}
            try:
                out.append((c, held, fit_generic(action, others, seed=seed, **{**dict(base or {}), **options})))
            except ModelError:  # no other type has enough successes: nothing to validate
                continue
    return out


def select_options(action: str, per_type: Mapping[str, tuple[np.ndarray, np.ndarray]],
                   results: Mapping[tuple[int, str], tuple[int, int]],
                   candidates: Sequence[Mapping[str, object]] = SELECTION_CANDIDATES, *, seed: int,
                   budget: Mapping[str, int] | None = None, base: Mapping[str, object] | None = None,
                   stage: str = "selection") -> GenericModel:
    """The generic model over all of `per_type` with `base` and the candidate options whose
    validation models (:func:`selection_fits`, same `base`) succeeded most often on their held-out
    types, pooled over the types: `results` maps (candidate index, held type) -> (successes,
    trials). Why leave-one-type-out: the model is for types it never saw, so its options are
    chosen by how it does on a type left out of its training, never on the objects it is reported
    on. Ties go to the earlier candidate. Every validation trial is added to the budget under
    `stage` (STAGES) and the table to the file (`selection` or `mode_selection`)."""
    if stage not in STAGES:
        raise ValueError(f"unknown selection stage {stage!r} (choose from: {', '.join(STAGES)})")
    wins = np.zeros(len(candidates), dtype=int)
    tried = np.zeros(len(candidates), dtype=int)
    for (c, _), (s, n) in sorted(results.items()):
        wins[c] += int(s)
        tried[c] += int(n)
    rate = np.where(tried > 0, wins / np.maximum(tried, 1), -1.0)
    chosen = int(np.argmax(rate))
    record = {"rule": "leave-one-type-out held-out success, pooled over the training types",
              "candidates": [dict(sorted((k, float(v)) for k, v in o.items())) for o in candidates],
              "successes": wins.tolist(), "trials": tried.tolist(), "chosen": chosen}
    spent = {**dict(budget or {}), stage: int(tried.sum())}
    return fit_generic(action, per_type, seed=seed, **{**dict(base or {}), **candidates[chosen],
                                                       "budget": spent, STAGES[stage]: record})
