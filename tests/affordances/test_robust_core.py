"""Fitting a KDE on the dense core of the successes (kde.dense_core, fit_model's `core`)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from afford.affordances.kde import dense_core
from afford.affordances.model import fit_model


def _core_and_far(rng: np.random.Generator, n_core: int = 90, n_far: int = 10) -> np.ndarray:
    """A tight cluster, then `n_far` points scattered far from it (like tipped landings)."""
    core = rng.normal(0.0, 0.02, size=(n_core, 3))
    far = rng.uniform(0.3, 1.0, size=(n_far, 3)) * rng.choice([-1.0, 1.0], size=(n_far, 3))
    return np.vstack([core, far])


def test_dense_core_leaves_out_the_scattered_far_points():
    data = _core_and_far(np.random.default_rng(0))
    keep = dense_core(data, [False] * 3, 0.1)
    assert keep.sum() == 90
    assert keep[:90].all() and not keep[90:].any()


def test_dense_core_of_zero_keeps_every_point():
    data = _core_and_far(np.random.default_rng(1))
    assert dense_core(data, [False] * 3, 0.0).all()


def test_dense_core_keeps_every_point_when_too_few_would_remain():
    data = np.random.default_rng(2).normal(size=(6, 4))  # 4-D needs 6 points
    assert dense_core(data, [False] * 4, 0.2).all()


@pytest.mark.parametrize("drop", [-0.1, 1.0])
def test_dense_core_refuses_a_fraction_outside_zero_to_one(drop):
    with pytest.raises(ValueError, match="fraction"):
        dense_core(np.zeros((10, 2)), [False, False], drop)


def test_dense_core_sees_angles_across_the_cut_as_neighbours():
    rng = np.random.default_rng(3)
    # Headings around +-pi: half just below pi, half just above -pi, one lone point at 0.
    a = np.r_[math.pi - np.abs(rng.normal(0, 0.03, 20)), -math.pi + np.abs(rng.normal(0, 0.03, 19)), 0.0]
    x = rng.normal(0.0, 0.02, a.size)
    keep = dense_core(np.c_[x, a], [False, True], 1 / a.size)
    assert not keep[-1] and keep[:-1].all()


def test_a_core_model_is_fitted_on_the_core_and_draws_less_scatter(catalogue, world):
    data = _core_and_far(np.random.default_rng(4)) + np.array([-0.45, 0.0, 0.0])
    full = fit_model("cube", "pickup", data, 300, seed=0, catalogue=catalogue, world=world)
    core = fit_model("cube", "pickup", data, 300, seed=0, catalogue=catalogue, world=world, core=0.1)
    assert core.n_successes == 90 and core.collection_successes == 100
    assert core.refinement == "core 0.1" and full.refinement == "none"
    assert core.budget == {"collection": 300}  # chosen from the collection alone: no trial
    spread = [np.std(m.kde.sample(2000, rng=np.random.default_rng(5)), axis=0).max() for m in (full, core)]
    assert spread[1] < 0.5 * spread[0]
