"""A success classifier p(success | x) over an action's parameters, to rank a KDE's draws.

A density of successes says where successes were, not where they were most likely: a region
tried often with a few successes is as dense as one tried rarely with all of them. The
classifier is fitted on labelled trials, failures included (the validation trials of the
bandwidth selection, judged by the held-out rule), and a sampler that ranks k KDE draws by it
keeps the one most likely to succeed.

The model is a quadratic logistic regression: features are the parameters (an angle as its
cosine and sine), standardized, with every square and pairwise product, so it can learn "near
this offset and low" (a bump) as well as "lower is better" (a slope). It is fitted by Newton's
method with an L2 penalty (no randomness: the same trials give the same weights bit for bit) and
stored as plain numbers in the model's JSON.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.special import expit

RIDGE = 1.0  # L2 penalty on the weights (not the intercept), in standardized units
NEWTON_STEPS = 50
MIN_EACH = 5  # fewest successes and fewest failures to fit a classifier at all


def _base(x: np.ndarray, angular: Sequence[bool]) -> np.ndarray:
    cols = []
    for j, is_angle in enumerate(angular):
        if is_angle:
            cols += [np.cos(x[:, j]), np.sin(x[:, j])]
        else:
            cols.append(x[:, j])
    return np.column_stack(cols)


@functools.lru_cache(maxsize=16)
def _pairs(m: int) -> tuple[np.ndarray, np.ndarray]:
    i, j = np.triu_indices(m)
    i.setflags(write=False)
    j.setflags(write=False)
    return i, j


def _quadratic(z: np.ndarray) -> np.ndarray:
    """[1, z, z_i z_j for i <= j], row by row. Filled in place of ``np.column_stack([ones, z,
    z[:, i] * z[:, j]])`` with ``np.triu_indices`` computed once per width: the same numbers in
    the same C-ordered matrix (tested against it), at a third of the cost; ranking a pickup
    model's 8 draws asked for it on every learned pickup draw."""
    n, m = z.shape
    i, j = _pairs(m)
    out = np.empty((n, 1 + m + i.size))
    out[:, 0] = 1.0
    out[:, 1:1 + m] = z
    np.multiply(z[:, i], z[:, j], out=out[:, 1 + m:])
    return out


@dataclass(frozen=True, eq=False)
class SuccessClassifier:
    angular: tuple[bool, ...]
    mean: np.ndarray  # of the base features
    scale: np.ndarray
    weights: np.ndarray  # intercept, linear, quadratic terms
    trials: int  # labelled trials it was fitted on
    successes: int

    def features(self, x: np.ndarray) -> np.ndarray:
        x = np.asarray(x, dtype=float).reshape(-1, len(self.angular))
        return _quadratic((_base(x, self.angular) - self.mean) / self.scale)

    def logit(self, x: np.ndarray) -> np.ndarray:
        return self.features(x) @ self.weights

    def probability(self, x: np.ndarray) -> np.ndarray:
        return expit(self.logit(x))

    def to_json(self) -> dict:
        return {"angular": list(self.angular), "mean": self.mean.tolist(),
                "scale": self.scale.tolist(), "weights": self.weights.tolist(),
                "trials": self.trials, "successes": self.successes}

    @classmethod
    def from_json(cls, data: dict) -> SuccessClassifier:
        return cls(tuple(bool(a) for a in data["angular"]), np.array(data["mean"], dtype=float),
                   np.array(data["scale"], dtype=float), np.array(data["weights"], dtype=float),
                   int(data["trials"]), int(data["successes"]))


def fit_classifier(params: np.ndarray, outcomes: np.ndarray, angular: Sequence[bool],
                   *, ridge: float = RIDGE) -> SuccessClassifier | None:
    """The quadratic logistic regression of `outcomes` (bool, n) on `params` (n, d); None when
    fewer than MIN_EACH trials succeeded or failed (nothing to tell apart)."""
    x = np.asarray(params, dtype=float).reshape(-1, len(angular))
    y = np.asarray(outcomes, dtype=bool).reshape(-1)
    keep = np.all(np.isfinite(x), axis=1)
    x, y = x[keep], y[keep]
    wins = int(y.sum())
    if wins < MIN_EACH or len(y) - wins < MIN_EACH:
        return None
    base = _base(x, angular)
    mean = base.mean(axis=0)
    scale = base.std(axis=0)
    scale = np.where(scale > 1e-9, scale, 1.0)
    f = _quadratic((base - mean) / scale)
    target = y.astype(float)
    penalty = np.full(f.shape[1], float(ridge))
    penalty[0] = 0.0
    w = np.zeros(f.shape[1])
    w[0] = np.log(wins / (len(y) - wins))
    for _ in range(NEWTON_STEPS):
        p = expit(f @ w)
        grad = f.T @ (p - target) + penalty * w
        hess = (f * (p * (1 - p))[:, None]).T @ f + np.diag(penalty) + 1e-9 * np.eye(len(w))
        step = np.linalg.solve(hess, grad)
        w = w - step
        if float(np.max(np.abs(step))) < 1e-10:
            break
    return SuccessClassifier(tuple(bool(a) for a in angular), mean, scale, w, int(len(y)), wins)
