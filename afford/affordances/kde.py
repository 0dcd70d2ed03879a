"""Kernel density estimates of affordance parameters, and how their bandwidth is chosen.

One :class:`AffordanceKDE` wraps a ``scipy.stats.gaussian_kde`` fitted on the parameters of the
successful attempts of one (object type, action).

Angles. A parameter marked angular (the agent's heading relative to the object, ``dyaw``) lives on
a circle. Before fitting it is re-expressed relative to the data's circular mean and wrapped to
[-pi, pi): ``u = wrap(dyaw - mean)``. Drawing from the KDE in ``u`` and wrapping the draw back,
``dyaw = wrap(u + mean)``, is exactly drawing from a KDE whose kernels are *wrapped* Gaussians, so
a kernel that straddles the cut at +-pi puts its mass on both sides as it should. The density
(used to select the bandwidth) is the wrapped density too: the linear KDE summed over the images
``u + 2 pi k`` for k in {-1, 0, 1} (enough while the kernel's width is below about 2 rad). Centring
on the circular mean keeps a concentrated angle (the drop's heading, which follows the object's
resting yaw) far from the cut, where the linear covariance that gaussian_kde uses is not
inflated by points split across it. We chose this over a (cos, sin) embedding because it keeps the
dimension equal to the number of parameters and never makes the data covariance near-singular
(a concentrated heading makes var(cos) ~ var(dyaw)^2).

Bandwidth. gaussian_kde's kernel covariance is the data covariance times ``factor**2``; Scott's
rule is ``factor = n ** (-1 / (d + 4))``. :func:`select_bandwidth` scores multipliers of Scott's
factor by a measured criterion and keeps the best:

- "loglik": k-fold held-out log-likelihood (mean log density of each held-out point under the
  KDE fitted on the other folds, with the fold's own Scott factor times the multiplier);
- "success": a success rate the caller measures for each candidate (``afford learn`` runs the
  learned sampler on simulated validation trials), ties going to the better log-likelihood.

The log-likelihood scores are kept in both cases. They favour factors near Scott's (a good
*density*), while success favours much smaller ones: a success region has hard edges (the field
of view, the drop height at which a tall box starts to topple) and a wide kernel spills over them.
Measured with 400 attempts (seed 0): held-out pickup success 0.64-0.81 at the log-likelihood's
choice (0.85-1 x Scott), 0.91-0.99 at the success criterion's (0.1-0.2 x Scott); rubber-block drop
0.36 against 0.66. Hence "success" is the default of ``afford learn``.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.linalg import get_lapack_funcs, solve_triangular
from scipy.special import logsumexp as scipy_logsumexp
from scipy.stats import gaussian_kde

from afford.geometry.poses import wrap_angle
from afford.lru import LRUCache

DEFAULT_MULTIPLIERS: tuple[float, ...] = (
    0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.7, 0.85, 1.0, 1.25, 1.5,
)
DEFAULT_FOLDS = 5
TWO_PI = 2.0 * math.pi
MODE_STEPS = 30  # mean-shift iterations: from a draw inside the data, the mode is reached in ~10-20
SPREAD_FLOOR = 1e-9  # m or rad: a data component whose sd is below this is constant (float noise)
MODES_CACHED = 256  # data-mode tables kept across KDE objects (see _shared_modes)
_MODES: LRUCache[tuple] = LRUCache(MODES_CACHED)
_UNSET = object()
NEGLIGIBLE = 800.0
"""A log density this far below another's adds exactly nothing to their logsumexp: exp(-745.2)
already rounds to 0.0 (see AffordanceKDE.logpdf)."""


def _logsumexp_steps(a: np.ndarray, axis: int) -> np.ndarray:
    """scipy's logsumexp (1.15 and later) of a real array, step by step without its array-API
    dispatch: the maxima taken out of the sum and counted, ``log1p`` of the rest, the direct
    formula where that is not finite. 2-3x faster on the (32, 150) arrays a sharpened draw
    asks for (logpdf was most of a learned sample call); used only where it gives scipy's
    bits (:data:`_FAST_LOGSUMEXP`), so densities, models and draws stay what they were."""
    a = np.asarray(a, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        a_max = np.max(a, axis=axis, keepdims=True)
        is_max = a == a_max
        # the count of maxima (an exact small integer, as the sum of ones was) and exp(a - max)
        # with the maxima left out, in place: the numbers scipy's where() gives wherever the
        # result is finite (a row whose maximum is -inf goes to the direct formula either way)
        m = np.count_nonzero(is_max, axis=axis, keepdims=True).astype(a.dtype)
        e = np.subtract(a, a_max)
        np.copyto(e, -np.inf, where=is_max)
        s = np.sum(np.exp(e, out=e), axis=axis, keepdims=True, dtype=a.dtype)
        s = np.where(s == 0, s, s / m)
        out = np.log1p(s) + np.log(m) + a_max
        finite = np.isfinite(out)
        if not finite.all():
            out = np.where(finite, out, np.log(np.sum(np.exp(a), axis=axis, keepdims=True)))
    return np.squeeze(out, axis=axis)


def _probe_arrays() -> list[tuple[np.ndarray, int]]:
    """Fixed arrays (no draw) with ties, wide and narrow spreads, -inf entries and rows."""
    grid = np.arange(32 * 150, dtype=float).reshape(32, 150)
    wide = -0.5 * (np.sin(grid * 0.37) * 40.0) ** 2
    narrow = -0.5 * (np.cos(grid * 1.3) * 1e-3) ** 2
    ties = wide.copy()
    ties[:, 7] = ties.max(axis=1)
    holes = narrow[:3, :20].copy()
    holes[0, 0] = -np.inf
    holes[2, :] = -np.inf
    return [(wide, 1), (narrow, 1), (ties, 1), (holes, 1), (holes, 0), (wide[:3], 0), (wide[:1, :1], 0)]


def _reproduces_scipy() -> bool:
    for a, axis in _probe_arrays():
        if np.asarray(_logsumexp_steps(a, axis)).tobytes() != np.asarray(scipy_logsumexp(a, axis=axis)).tobytes():
            return False
    return True


_FAST_LOGSUMEXP = _reproduces_scipy()  # False with a scipy whose logsumexp computes otherwise


def logsumexp(a: np.ndarray, axis: int) -> np.ndarray:
    return _logsumexp_steps(a, axis) if _FAST_LOGSUMEXP else scipy_logsumexp(a, axis=axis)


class KDEError(ValueError):
    """The data cannot support a KDE (too few points, or a degenerate spread)."""


def scott_factor(n: int, d: int) -> float:
    return float(n ** (-1.0 / (d + 4)))


def min_points(d: int) -> int:
    """Fewest successes a d-dimensional KDE is fitted on (fewer: the action counts as impossible)."""
    return d + 2


def circular_mean(a: np.ndarray) -> float:
    return float(math.atan2(float(np.mean(np.sin(a))), float(np.mean(np.cos(a)))))


def _triangular_solver(chol: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
    """``b -> solve_triangular(chol, b, lower=True)`` for a finite (d, m) b: the LAPACK call
    scipy makes (trtrs, on the factor's transpose when it is not Fortran-ordered, as scipy
    does), without the wrapper's validation and dispatch, a third of a whitening's cost.
    The same routine on the same numbers gives the same bits (tested)."""
    a = np.asarray(chol, dtype=float)
    (trtrs,) = get_lapack_funcs(("trtrs",), (a,))
    fortran = bool(a.flags.f_contiguous)
    a_used = a if fortran else a.T

    def solve(b: np.ndarray) -> np.ndarray:
        if not np.isfinite(b).all():
            return solve_triangular(a, b, lower=True)  # scipy's own error
        x, info = trtrs(a_used, b, overwrite_b=False, lower=fortran, trans=0 if fortran else 1,
                        unitdiag=False)
        if info != 0:
            return solve_triangular(a, b, lower=True)  # scipy's own error
        return x

    return solve


def _resampler(kde: gaussian_kde) -> Callable[[int, np.random.Generator], np.ndarray] | None:
    """``(n, rng) -> kde.resample(n, seed=rng)`` for a Generator, with what the call computes
    from the KDE alone (the covariance's SVD and its check, the weights' cumulative sum) done
    once: the same draws from the generator (n x d normals, then n uniforms) through the same
    operations (Generator.multivariate_normal's SVD method, Generator.choice with p), so the
    same bits and the generator left where it was (tested; probed here on this KDE itself, and
    None, meaning gaussian_kde.resample, where the probe differs or the covariance fails
    numpy's positive semi-definite check). Why: resample redid the SVD, the check and the
    cumulative sum on every call, most of a learned draw's sampling cost."""
    cov = np.array(kde.covariance, dtype=np.double)
    d = int(kde.d)
    u, s, vh = np.linalg.svd(cov)
    if not np.allclose(np.dot(vh.T * s, vh), cov, rtol=1e-8, atol=1e-8):
        return None  # numpy warns on every draw: leave that to it
    factor = (u * np.sqrt(s)).T  # a view, as numpy's `x @ _factor.T`
    mean = np.zeros((d,), float)
    cdf = np.array(kde.weights, dtype=np.double).cumsum()
    cdf /= cdf[-1]
    dataset = kde.dataset

    def draw(n: int, rng: np.random.Generator) -> np.ndarray:
        x = rng.standard_normal([n, d]).reshape(-1, d)
        x = mean + x @ factor
        norm = x.reshape(n, d).T
        idx = np.asarray(cdf.searchsorted(rng.random(n), side="right"), dtype=np.int64)
        return dataset[:, idx] + norm

    probe = [np.random.default_rng(seed) for seed in (0, 0)]
    for size in (1, 128):
        mine, theirs = draw(size, probe[0]), kde.resample(size, seed=probe[1])
        if mine.tobytes() != np.asarray(theirs).tobytes():
            return None
    if probe[0].bit_generator.state != probe[1].bit_generator.state:
        return None
    return draw


class AffordanceKDE:
    """A Gaussian KDE over parameter vectors, some of whose components may be angles."""

    def __init__(self, data: np.ndarray, angular: Sequence[bool], factor: float):
        data = np.asarray(data, dtype=float)
        if data.ndim != 2 or data.shape[1] != len(angular):
            raise KDEError(f"expected an (n, {len(angular)}) array, got shape {data.shape}")
        n, d = data.shape
        if n < min_points(d):
            raise KDEError(f"{n} points cannot support a {d}-D KDE (need {min_points(d)})")
        self.angular = np.array(angular, dtype=bool)
        self.factor = float(factor)
        self.centre = np.zeros(d)
        for i in np.flatnonzero(self.angular):
            self.centre[i] = circular_mean(data[:, i])
        linear = self._to_linear(data)
        # A component with exactly one value (dz when every drop was released at one height)
        # has no spread: left in, it makes the covariance singular and the fit worked only when
        # float rounding in the mean happened to leave a tiny variance. It is held constant
        # instead: the kernel spans the other components and every draw takes that value.
        self.constant = np.all(linear == linear[:1], axis=0)
        self.value = np.where(self.constant, linear[0], 0.0)
        if self.constant.all():
            raise KDEError("every component of the data is constant")
        try:
            self._kde = gaussian_kde(linear[:, ~self.constant].T, bw_method=self.factor)
        except np.linalg.LinAlgError as exc:
            raise KDEError(f"the data's covariance is singular ({exc})") from None
        images = [(-TWO_PI, 0.0, TWO_PI) if a else (0.0,) for a in self.angular[~self.constant]]
        self._shifts = np.array(list(itertools.product(*images)))  # (m, d)
        self._centre_image = int(np.flatnonzero((self._shifts == 0.0).all(axis=1))[0])
        self._modes: dict = {}  # (factor, steps) -> _data_modes(...)
        # The kernel's Cholesky factor and the data whitened by it, about the data's mean (so a
        # component with no spread stays O(1) in kernel units instead of ~1e16), for logpdf.
        chol = getattr(self._kde, "cho_cov", None)
        self._chol = np.linalg.cholesky(self._kde.covariance) if chol is None else np.asarray(chol)
        self._trtrs = _triangular_solver(self._chol)
        self._mean = self._kde.dataset.mean(axis=1)
        self._white = self._whiten(self._kde.dataset.T)
        self._white2 = (self._white ** 2).sum(axis=1)
        self._white_lo, self._white_hi = self._white.min(axis=0), self._white.max(axis=0)
        self._white2_max = float(self._white2.max())
        self._lognorm = (-math.log(n) - 0.5 * self._kde.d * math.log(TWO_PI)
                         - float(np.sum(np.log(np.diag(self._chol)))))
        self._draw: object = _UNSET  # _resampler(self._kde) once sampled (None: resample's own)

    @property
    def dimension(self) -> int:
        return int(self.angular.size)

    def _to_linear(self, x: np.ndarray) -> np.ndarray:
        u = np.array(x, dtype=float, copy=True)
        a = self.angular
        u[:, a] = wrap_angle(u[:, a] - self.centre[a])
        return u

    def sample(self, n: int, *, rng: np.random.Generator) -> np.ndarray:
        """n draws, shape (n, d), angles wrapped to [-pi, pi)."""
        if self._draw is _UNSET:
            self._draw = _resampler(self._kde)
        if self._draw is not None and isinstance(rng, np.random.Generator):
            live = self._draw(int(n), rng)
        else:
            live = self._kde.resample(n, seed=rng)
        u = self._full(live.T)
        a = self.angular
        u[:, a] = wrap_angle(u[:, a] + self.centre[a])
        return u

    def _full(self, live: np.ndarray) -> np.ndarray:
        """Rows of the varying components -> full rows, the constant components at their value."""
        u = np.repeat(self.value[None, :], live.shape[0], axis=0)
        u[:, ~self.constant] = live
        return u

    def _whiten(self, u: np.ndarray) -> np.ndarray:
        return self._trtrs((u - self._mean).T).T

    def logpdf(self, x: np.ndarray) -> np.ndarray:
        """Log density of each row of x (the wrapped density along the angular components).

        Computed here, not by gaussian_kde.logpdf, which whitens every (point, data point)
        difference separately: sharpening asks for the density of 32 x 16 draws per sample call,
        and that cost 0.15 s of CPU per call under load; this whitens each row once."""
        u = self._to_linear(np.atleast_2d(np.asarray(x, dtype=float)))[:, ~self.constant]
        images, c = len(self._shifts), self._centre_image
        logs = np.full((images, u.shape[0]), -np.inf)  # (image, row), as np.stack gave them
        logs[c] = logsumexp(self._terms(self._whiten(u + self._shifts[c])), axis=1) + self._lognorm
        # A shifted image's log density is at most its row's largest term + log n (+ the norm).
        # One NEGLIGIBLE below the unshifted image's adds exactly nothing to the sum over images
        # (its exp(log - max) underflows to 0.0, as exp(-inf) does, and it is not the maximum),
        # so for a heading far from the cut it is not computed and -inf stands for it: not at all
        # when the whitened data's bounding box is far enough from every row (a lower bound on
        # each row's nearest squared distance, with room for the rounding of both), else only
        # for the rows whose largest term is. Tested against the loop over every image.
        slack = self._lognorm + math.log(self._white.shape[0]) + 1.0
        for i, s in enumerate(self._shifts):
            if i == c:
                continue
            z = self._whiten(u + s)
            out = np.maximum(np.maximum(self._white_lo - z, z - self._white_hi), 0.0)
            near = ((out ** 2).sum(axis=1) * (1.0 - 1e-9)
                    - 1e-9 * ((z ** 2).sum(axis=1) + self._white2_max + 1.0))
            if np.all(logs[c] - (-0.5 * near + slack) > NEGLIGIBLE):
                continue
            a = self._terms(z)
            need = ~(logs[c] - (a.max(axis=1) + slack) > NEGLIGIBLE)
            if need.any():
                logs[i, need] = logsumexp(a[need], axis=1) + self._lognorm
        return logsumexp(logs, axis=0)

    def _terms(self, z: np.ndarray) -> np.ndarray:
        """-0.5 |z - w|^2 for each whitened row z and data point w, (m, n): by the expansion (one
        matrix product); about the data's mean the terms are a few hundred at most, so the
        cancellation costs ~1e-13."""
        d2 = np.maximum((z ** 2).sum(axis=1)[:, None] + self._white2[None, :]
                        - 2.0 * z @ self._white.T, 0.0)
        return np.multiply(d2, -0.5, out=d2)

    def toward_mode(self, x: np.ndarray, *, factor: float, steps: int = MODE_STEPS) -> np.ndarray:
        """Each row of x moved to the mode that its nearest data point's mean shift climbs to,
        the density's kernels being the data's covariance times ``factor**2`` (not the KDE's own
        factor: a kernel as narrow as a chosen bandwidth, 0.1-0.3 x Scott's, has a mode at almost
        every data point). Nearness is in the same whitened units. Angles are wrapped back.
        Deterministic: no draw. The data's modes are computed once per factor (the KDE's draws
        lie within a fraction of a kernel of a data point, so this is the mean shift from the
        draw, up to that fraction, at 1/30 of the cost).

        Why: a draw from a density of landings is an agent pose whose landing scattered once
        already (release noise); executing it scatters again, so a plain draw lands with about
        twice the noise's variance. The mode of the landings' density is the pose whose landings
        were most consistent; moving draws toward it, locally (mean shift keeps each draw on its
        own mode, so a type that falls two ways keeps both), removes the first scatter.
        A component with no spread in the data (a collection that always released from the same
        height) takes no part in the distances; it is averaged like the rest."""
        if not (math.isfinite(factor) and factor > 0.0):
            raise ValueError(f"the mean shift's kernel factor must be positive, got {factor}")
        x = np.atleast_2d(np.asarray(x, dtype=float))
        key = (float(factor), int(steps))
        if key not in self._modes:
            self._modes[key] = self._shared_modes(float(factor), int(steps))
        whiten, white, modes = self._modes[key]
        if whiten is None:  # every point the same: that point is the mode
            u = self._full(np.repeat(modes[:1], x.shape[0], axis=0))
        else:
            z = whiten(self._to_linear(x)[:, ~self.constant])
            nearest = np.argmin(_squared_distances(z, white), axis=1)
            u = self._full(modes[nearest])
        a = self.angular
        u[:, a] = wrap_angle(u[:, a] + self.centre[a])
        return u

    def _shared_modes(self, factor: float, steps: int):
        """:meth:`_data_modes`, shared by every KDE on the same data, kernel and mean shift.

        Why: an episode loads its models afresh, so each KDE object is new and its own cache
        empty; the mean shift over the data (n x n distances, 30 steps) was about 10% of a Task 1
        learned solve. The table is a deterministic function of the key (the bytes of the data
        and the kernel), so sharing it changes no draw."""
        key = (self._kde.dataset.shape, self._kde.dataset.tobytes(),
               np.asarray(self._kde.covariance).tobytes(), self.factor, factor, steps)  # fmt: skip

        def make():
            table = self._data_modes(factor, steps)
            for array in table[1:]:
                if array is not None:
                    array.setflags(write=False)
            return table

        return _MODES.get(key, make)

    def _data_modes(self, factor: float, steps: int):
        """(whiten, the data whitened, each data point's mode after `steps` mean-shift
        iterations), in linear coordinates; whiten is None when no component has spread."""
        data = self._kde.dataset.T  # (n, d), linear (angles relative to their circular mean)
        cov = np.atleast_2d(self._kde.covariance) / self.factor ** 2  # the data's covariance
        sd = np.sqrt(np.clip(np.diag(cov), 0.0, None))
        live = sd > SPREAD_FLOOR
        if not live.any():
            return None, None, data
        try:
            chol = np.linalg.cholesky(cov[np.ix_(live, live)])
        except np.linalg.LinAlgError:  # collinear components: their own spreads only
            chol = np.diag(sd[live])

        def whiten(u: np.ndarray) -> np.ndarray:
            return np.linalg.solve(chol, u[:, live].T).T / factor

        white = whiten(data)
        u = data.copy()
        for _ in range(steps):
            w = _gaussian_weights(whiten(u), white)
            u = (w @ data) / w.sum(axis=1, keepdims=True)
        return whiten, white, u


def _squared_distances(z: np.ndarray, white: np.ndarray) -> np.ndarray:
    """The (m, n) squared distances between the rows of z and of white, bit for bit as
    ``((z[:, None] - white[None]) ** 2).sum(axis=-1)`` (numpy sums a short last axis in order,
    so adding the components' squares one by one gives its bits; tested against it), without
    its (m, n, d) temporaries: a third of a mean-shift step's cost. From 8 components numpy
    sums in blocks, so there the expression itself is used."""
    if z.shape[1] >= 8:
        return ((z[:, None, :] - white[None, :, :]) ** 2).sum(axis=-1)
    d2 = np.subtract(z[:, :1], white[None, :, 0])
    d2 *= d2
    for c in range(1, z.shape[1]):
        t = np.subtract(z[:, c:c + 1], white[None, :, c])
        t *= t
        d2 += t
    return d2


def _gaussian_weights(z: np.ndarray, white: np.ndarray) -> np.ndarray:
    """``exp(-0.5 * (d2 - d2.min(axis=1)))`` of :func:`_squared_distances`, in place."""
    d2 = _squared_distances(z, white)
    d2 -= d2.min(axis=1, keepdims=True)
    d2 *= -0.5
    return np.exp(d2, out=d2)


def dense_core(data: np.ndarray, angular: Sequence[bool], drop: float) -> np.ndarray:
    """A boolean mask of the rows of `data` kept when the fraction `drop` whose density is lowest
    is left out: the density is a KDE at Scott's factor fitted on all of `data` (each point's own
    kernel adds the same constant to every density, so the order is the leave-one-out order).

    Scott's factor scales the data's covariance, which a few far points (a drop's tipped
    landings) inflate; fitting on the dense core keeps the kernels the size of the core's spread.
    drop = 0 keeps every row. Fewer than ``min_points(d)`` rows would be kept: all are kept."""
    data = np.asarray(data, dtype=float)
    n, d = data.shape
    if not 0.0 <= drop < 1.0:
        raise ValueError(f"the fraction left out must be in [0, 1), got {drop}")
    keep = np.ones(n, dtype=bool)
    n_out = int(math.floor(drop * n))
    if n_out == 0 or n - n_out < min_points(d):
        return keep
    density = AffordanceKDE(data, angular, scott_factor(n, d)).logpdf(data)
    keep[np.argsort(density, kind="stable")[:n_out]] = False
    return keep


@dataclass(frozen=True)
class BandwidthSelection:
    """The chosen kernel factor, with the scores every candidate got."""

    factor: float  # the absolute gaussian_kde factor used on all the data
    multiplier: float  # factor / Scott's factor
    scott_factor: float
    criterion: str
    multipliers: tuple[float, ...]
    scores: tuple[float, ...]  # the criterion's score of each multiplier (higher is better)
    loglik: tuple[float, ...] = ()  # k-fold mean held-out log-likelihood per point, each multiplier

    @property
    def scott_score(self) -> float | None:
        """The criterion's score of Scott's factor (multiplier 1), if it was a candidate."""
        for m, s in zip(self.multipliers, self.scores, strict=False):
            if m == 1.0:
                return s
        return None

    def to_json(self) -> dict:
        return {
            "factor": self.factor,
            "multiplier": self.multiplier,
            "scott_factor": self.scott_factor,
            "criterion": self.criterion,
            "multipliers": list(self.multipliers),
            # JSON has no infinities: a candidate whose KDE could not be fitted scores null.
            "scores": [s if math.isfinite(s) else None for s in self.scores],
            "loglik": [s if math.isfinite(s) else None for s in self.loglik],
        }

    @classmethod
    def from_json(cls, data: dict) -> BandwidthSelection:
        return cls(
            factor=float(data["factor"]),
            multiplier=float(data["multiplier"]),
            scott_factor=float(data["scott_factor"]),
            criterion=str(data["criterion"]),
            multipliers=tuple(float(m) for m in data["multipliers"]),
            scores=tuple(-math.inf if s is None else float(s) for s in data["scores"]),
            loglik=tuple(-math.inf if s is None else float(s) for s in data.get("loglik", ())),
        )


def _folds(n: int, k: int) -> list[np.ndarray]:
    # Interleaved folds: the attempts are already in random order, so no shuffle (and no rng).
    idx = np.arange(n)
    return [idx[i::k] for i in range(k)]


def loglik_scores(
    data: np.ndarray, angular: Sequence[bool], multipliers: Sequence[float], folds: int = DEFAULT_FOLDS
) -> tuple[int, tuple[float, ...]]:
    """(k, mean k-fold held-out log-likelihood per point for each multiplier of Scott's factor);
    k = 0 and no scores when there are too few points for every training fold to fit a KDE."""
    data = np.asarray(data, dtype=float)
    n, d = data.shape
    k = min(folds, n)
    parts = _folds(n, k) if k >= 2 else []
    if not parts or n - max(len(p) for p in parts) < min_points(d) + 1:
        return 0, ()
    scores = []
    for m in multipliers:
        total = 0.0
        for test in parts:
            train = np.delete(data, test, axis=0)
            try:
                kde = AffordanceKDE(train, angular, m * scott_factor(len(train), d))
                total += float(np.sum(kde.logpdf(data[test])))
            except KDEError:
                total = -math.inf
                break
        scores.append(total / n if math.isfinite(total) else -math.inf)
    return k, tuple(float(s) for s in scores)


def select_bandwidth(
    data: np.ndarray,
    angular: Sequence[bool],
    *,
    multipliers: Sequence[float] = DEFAULT_MULTIPLIERS,
    folds: int = DEFAULT_FOLDS,
    success: Callable[[float], float] | None = None,
    success_name: str = "validation success rate",
) -> BandwidthSelection:
    """Pick a multiplier of Scott's factor by a measured criterion.

    Without `success`: the best k-fold held-out log-likelihood. With it: the best
    ``success(factor)`` (a held-out success rate measured by the caller, e.g. in simulation),
    ties going to the better log-likelihood. The log-likelihood scores are computed and kept in
    both cases. With too few points for cross-validation and no `success`, Scott's rule is used
    and ``criterion`` says so.
    """
    data = np.asarray(data, dtype=float)
    n, d = data.shape
    scott = scott_factor(n, d)
    mults = tuple(float(m) for m in multipliers)
    k, loglik = loglik_scores(data, angular, mults, folds)
    if success is None:
        if not loglik:
            return BandwidthSelection(scott, 1.0, scott, "scott (too few points for cross-validation)",
                                      (), (), ())
        best = int(np.argmax(loglik))
        return BandwidthSelection(mults[best] * scott, mults[best], scott,
                                  f"{k}-fold held-out log-likelihood", mults, loglik, loglik)
    rates = tuple(float(success(m * scott)) for m in mults)
    tie = loglik if loglik else tuple(-abs(math.log(m)) for m in mults)  # else: nearest to Scott
    best = max(range(len(mults)), key=lambda i: (rates[i], tie[i]))
    return BandwidthSelection(mults[best] * scott, mults[best], scott, success_name, mults, rates,
                              loglik)
