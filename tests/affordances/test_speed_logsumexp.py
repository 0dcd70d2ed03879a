"""The KDE's own logsumexp gives scipy's bits, so densities and sharpened draws are unchanged."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.special import logsumexp as scipy_logsumexp

from afford.affordances import kde as kde_module
from afford.affordances.kde import AffordanceKDE, _logsumexp_steps


@pytest.mark.skipif(not kde_module._FAST_LOGSUMEXP, reason="this scipy computes logsumexp otherwise")
def test_the_step_by_step_logsumexp_matches_scipy_bit_for_bit():
    rng = np.random.default_rng(0)
    for trial in range(400):
        shape = [(32, 150), (1, 150), (3, 32), (16, 7)][trial % 4]
        a = -0.5 * np.abs(rng.normal(0.0, [1.0, 30.0, 1e-3][trial % 3], shape)) ** 2
        if trial % 5 == 0:
            a[:, 0] = a.max(axis=1)  # ties at the maximum
        if trial % 7 == 0:
            a[0, 0] = -np.inf
        for axis in (0, 1):
            assert _logsumexp_steps(a, axis).tobytes() == np.asarray(scipy_logsumexp(a, axis=axis)).tobytes()


def test_densities_are_the_same_with_scipys_logsumexp(monkeypatch):
    rng = np.random.default_rng(1)
    data = np.c_[rng.normal(0.0, 0.05, (60, 2)), rng.normal(3.0, 0.3, 60)]
    kde = AffordanceKDE(data, [False, False, True], 0.3)
    x = kde.sample(32, rng=np.random.default_rng(2))
    fast = kde.logpdf(x)
    monkeypatch.setattr(kde_module, "_FAST_LOGSUMEXP", False)
    assert kde.logpdf(x).tobytes() == fast.tobytes()
