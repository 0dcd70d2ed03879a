"""The learned sampler's faster draws give the bits the replaced code gave, and leave the generator
where it left it: the KDE's density (one logsumexp over every image, LAPACK's triangular solve
called directly), its sampling (resample's SVD and cumulative sum done once), the classifier's
quadratic features, and KDEs shared between model objects on the same data. Each is compared
with the code it replaced, kept here."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.linalg import solve_triangular
from scipy.special import logsumexp as scipy_logsumexp

from afford.affordances import classifier as classifier_module
from afford.affordances import kde as kde_module
from afford.affordances import model as model_module
from afford.affordances.classifier import SuccessClassifier, _base, _quadratic
from afford.affordances.kde import (
    AffordanceKDE,
    BandwidthSelection,
    _logsumexp_steps,
    logsumexp,
    scott_factor,
)
from afford.affordances.model import AffordanceModel, ModelStatus, ModeSelection
from afford.lru import LRUCache


def _data(seed: int, n: int = 80, *, constant: bool = False, spread: float = 1.0) -> np.ndarray:
    """Points like a drop model's features (x, y, heading, height), the height constant if
    asked, the heading near the cut at +-pi for odd seeds."""
    rng = np.random.default_rng(seed)
    centre = math.pi - 0.1 if seed % 2 else 0.5
    xy = rng.normal(0.0, 0.05 * spread, (n, 2)) @ np.array([[1.0, 0.3], [0.0, 1.0]])
    yaw = (rng.normal(centre, 0.3 * spread, n) + math.pi) % (2 * math.pi) - math.pi
    dz = np.full(n, 0.12) if constant else rng.normal(0.2, 0.04, n)
    return np.c_[xy, yaw, dz]


ANGULAR = (False, False, True, False)


def _kdes():
    for seed in range(8):
        data = _data(seed, 40 + 20 * seed, constant=seed % 3 == 0, spread=0.5 + 0.3 * seed)
        factor = scott_factor(len(data), 4) * (0.1, 0.3, 1.0, 1.5)[seed % 4]
        yield AffordanceKDE(data, ANGULAR, factor)
    # a pickup-like model: no constant component, three parameters
    data = _data(9)[:, :3]
    yield AffordanceKDE(data, ANGULAR[:3], 0.25 * scott_factor(len(data), 3))


def _logpdf_loop(kde: AffordanceKDE, x: np.ndarray) -> np.ndarray:
    """AffordanceKDE.logpdf before: one whitening (scipy's solve_triangular) and one logsumexp
    per image of the angles."""
    u = kde._to_linear(np.atleast_2d(np.asarray(x, dtype=float)))[:, ~kde.constant]
    logs = []
    for s in kde._shifts:
        z = solve_triangular(kde._chol, (u + s - kde._mean).T, lower=True).T
        d2 = np.maximum((z ** 2).sum(axis=1)[:, None] + kde._white2[None, :]
                        - 2.0 * z @ kde._white.T, 0.0)
        logs.append(logsumexp(-0.5 * d2, axis=1) + kde._lognorm)
    return logsumexp(np.stack(logs), axis=0)


def _sample_resample(kde: AffordanceKDE, n: int, rng: np.random.Generator) -> np.ndarray:
    """AffordanceKDE.sample before: gaussian_kde.resample on every call."""
    u = kde._full(kde._kde.resample(n, seed=rng).T)
    a = kde.angular
    u[:, a] = (u[:, a] + kde.centre[a] + math.pi) % (2 * math.pi) - math.pi
    return u


def test_the_density_is_the_loops_bit_for_bit():
    rng = np.random.default_rng(0)
    for kde in _kdes():
        data = kde._kde.dataset.T
        for rows in (1, 8, 30, 32, 150, 512):
            x = kde.sample(rows, rng=rng)
            assert kde.logpdf(x).tobytes() == _logpdf_loop(kde, x).tobytes()
        full = kde._full(data)
        assert kde.logpdf(full).tobytes() == _logpdf_loop(kde, full).tobytes()
        # anywhere, headings all round the circle (so some rows need the shifted images)
        x = np.c_[rng.normal(0.0, 0.2, (200, 2)), rng.uniform(-math.pi, math.pi, 200),
                  rng.normal(0.2, 0.05, 200)][:, :kde.dimension]
        assert kde.logpdf(x).tobytes() == _logpdf_loop(kde, x).tobytes()


def test_the_whitening_is_scipys_solve_triangular_bit_for_bit():
    rng = np.random.default_rng(1)
    for kde in _kdes():
        d = kde._kde.d
        for rows in (1, 32, 150):
            u = rng.normal(0.0, 0.3, (rows, d))
            expected = solve_triangular(kde._chol, (u - kde._mean).T, lower=True).T
            assert kde._whiten(u).tobytes() == expected.tobytes()
        with pytest.raises(ValueError):
            kde._whiten(np.full((2, d), np.nan))  # scipy's finite check, as before


def test_draws_are_resamples_bit_for_bit_and_leave_the_generator_where_it_left_it():
    for i, kde in enumerate(_kdes()):
        for n in (1, 5, 32, 128, 512):
            mine, theirs = np.random.default_rng(100 + i), np.random.default_rng(100 + i)
            for _ in range(3):
                assert kde.sample(n, rng=mine).tobytes() == _sample_resample(kde, n, theirs).tobytes()
            assert mine.bit_generator.state == theirs.bit_generator.state
        assert kde._draw is not None  # the fast path was the one tested


def test_a_kde_whose_draws_the_probe_cannot_reproduce_samples_through_resample(monkeypatch):
    monkeypatch.setattr(kde_module, "_resampler", lambda kde: None)
    kde = next(_kdes())
    mine, theirs = np.random.default_rng(7), np.random.default_rng(7)
    assert kde.sample(16, rng=mine).tobytes() == _sample_resample(kde, 16, theirs).tobytes()
    assert kde._draw is None


def _quadratic_stack(z: np.ndarray) -> np.ndarray:
    """classifier._quadratic before."""
    i, j = np.triu_indices(z.shape[1])
    return np.column_stack([np.ones(len(z)), z, z[:, i] * z[:, j]])


def test_the_classifiers_quadratic_features_are_the_stacked_ones_bit_for_bit():
    rng = np.random.default_rng(2)
    for m in (1, 3, 4, 6):
        for rows in (1, 8, 128):
            z = rng.normal(0.0, 2.0, (rows, m))
            new, old = _quadratic(z), _quadratic_stack(z)
            assert new.shape == old.shape and new.flags.c_contiguous
            assert new.tobytes() == old.tobytes()
    angular = (False, False, True)
    x = rng.normal(0.0, 1.0, (50, 3))
    clf = SuccessClassifier(angular, rng.normal(size=4), rng.uniform(0.5, 2.0, 4), rng.normal(size=15), 50, 20)
    old = _quadratic_stack((_base(x, angular) - clf.mean) / clf.scale) @ clf.weights
    assert clf.logit(x).tobytes() == old.tobytes()
    assert classifier_module._pairs(3)[0].flags.writeable is False


def _model(data: np.ndarray, factor: float, mode: float | None = 0.6) -> AffordanceModel:
    bandwidth = BandwidthSelection(factor, 1.0, factor, "test", (), ())
    return AffordanceModel("cube", "drop", ModelStatus.POSSIBLE, data, attempts=len(data),
                           bandwidth=bandwidth, seed=0, catalogue_hash="", type_hash="",
                           world_hash="", sharpen=32,
                           mode=None if mode is None else ModeSelection(1.0, mode))


def test_model_objects_on_the_same_data_share_one_kde_and_draw_what_a_fresh_fit_draws(monkeypatch):
    monkeypatch.setattr(model_module, "_KDES", LRUCache(4))
    data = _data(3)
    first, again = _model(data, 0.2), _model(data.copy(), 0.2)
    assert first.kde is again.kde
    assert _model(data, 0.3).kde is not first.kde  # another factor: its own fit
    fresh = AffordanceKDE(first.features(data), first.space.angular, 0.2)
    for seed in range(5):
        got = list(again.draws(16, rng=np.random.default_rng(seed)))
        rng = np.random.default_rng(seed)
        raw = fresh.sample(16 * 32, rng=rng).reshape(16, 32, -1)
        for i, row in enumerate(got):
            score = _logpdf_loop(fresh, raw[i])
            best = fresh.toward_mode(raw[i][None, np.argmax(score)], factor=0.6)
            assert row.tobytes() == first.params(best)[0].tobytes()
    for seed in range(6):
        _model(_data(10 + seed), 0.2).kde  # noqa: B018 (fits and keeps it)
    assert len(model_module._KDES) == 4


@pytest.mark.skipif(not kde_module._FAST_LOGSUMEXP, reason="this scipy computes logsumexp otherwise")
def test_the_logsumexp_matches_scipy_on_every_images_rows_and_on_rows_without_a_finite_maximum():
    rng = np.random.default_rng(3)
    for trial in range(200):
        a = -0.5 * rng.normal(0.0, [1.0, 30.0, 1e-3, 300.0][trial % 4], (96, 150)) ** 2
        a[0] = -np.inf  # every entry -inf: the direct formula
        a[1, :3] = np.inf
        a[2, 5] = np.nan
        a[3, :] = a[3, 0]  # every entry the maximum
        a[4, rng.integers(150, size=4)] = a[4].max()
        for axis in (0, 1):
            assert (_logsumexp_steps(a, axis).tobytes()
                    == np.asarray(scipy_logsumexp(a, axis=axis)).tobytes())


def _data_modes_broadcast(kde: AffordanceKDE, factor: float, steps: int) -> np.ndarray:
    """AffordanceKDE._data_modes's mean shift before: the (n, n, d) differences squared and summed."""
    whiten, white, _ = kde._data_modes(factor, 0)
    data = kde._kde.dataset.T
    u = data.copy()
    for _ in range(steps):
        d2 = ((whiten(u)[:, None, :] - white[None, :, :]) ** 2).sum(axis=-1)
        w = np.exp(-0.5 * (d2 - d2.min(axis=1, keepdims=True)))
        u = (w @ data) / w.sum(axis=1, keepdims=True)
    return u


def test_the_mean_shift_and_the_nearest_point_are_the_broadcast_ones_bit_for_bit():
    rng = np.random.default_rng(4)
    for kde in _kdes():
        for factor in (0.3, 1.07):
            _, _, modes = kde._data_modes(factor, 30)
            assert modes.tobytes() == _data_modes_broadcast(kde, factor, 30).tobytes()
    for d in range(1, 10):
        for m, n in ((1, 150), (16, 150), (150, 150)):
            z, white = rng.normal(0.0, 3.0, (m, d)), rng.normal(0.0, 3.0, (n, d))
            expected = ((z[:, None, :] - white[None, :, :]) ** 2).sum(axis=-1)
            assert kde_module._squared_distances(z, white).tobytes() == expected.tobytes()


def test_images_are_left_out_only_where_they_add_nothing(monkeypatch):
    """A heading spread near the cut: some rows need the shifted images, some do not; the
    densities are the loop's either way, also at points far out and on the cut."""
    rng = np.random.default_rng(5)
    data = np.c_[rng.normal(0.0, 0.05, (120, 2)), rng.normal(0.0, 1.2, 120)]
    data[:, 2] = (data[:, 2] + math.pi) % (2 * math.pi) - math.pi
    kde = AffordanceKDE(data, ANGULAR[:3], 0.2 * scott_factor(120, 3))
    rows = []
    original = kde_module.logsumexp

    def spy(a, axis):
        rows.append(a.shape[0])
        return original(a, axis)

    monkeypatch.setattr(kde_module, "logsumexp", spy)
    x = np.r_[kde.sample(256, rng=rng), [[0.0, 0.0, math.pi], [0.0, 0.0, -math.pi], [5.0, -5.0, 3.0]]]
    assert kde.logpdf(x).tobytes() == _logpdf_loop(kde, x).tobytes()
    assert rows[0] == len(x) and 0 < rows[1] < 2 * len(x)  # the centre, then only some rows
    rows.clear()
    narrow = next(_kdes())
    x = narrow.sample(64, rng=rng)
    assert narrow.logpdf(x).tobytes() == _logpdf_loop(narrow, x).tobytes()
    assert rows == [64, 3]  # no shifted image computed at all
    for bad in (narrow.logpdf, lambda x: _logpdf_loop(narrow, x)):  # NaN: scipy's error, as before
        with pytest.raises(ValueError):
            bad(np.full((1, 4), np.nan))
