import math

import numpy as np
import pytest

from afford.affordances.kde import AffordanceKDE, KDEError, scott_factor, select_bandwidth


def _wrapped_cluster(n, centre, spread, rng):
    a = centre + rng.normal(0, spread, n)
    return (a + math.pi) % (2 * math.pi) - math.pi


def test_angles_straddling_the_cut_are_sampled_around_it_not_across_the_circle():
    rng = np.random.default_rng(0)
    data = np.c_[rng.normal(0, 0.1, 200), _wrapped_cluster(200, math.pi, 0.1, rng)]
    kde = AffordanceKDE(data, [False, True], 0.5)
    draws = kde.sample(2000, rng=np.random.default_rng(1))
    assert np.all(np.abs(draws[:, 1]) <= math.pi)
    # every draw is near +-pi: the distance to pi around the circle stays small
    gap = np.abs((draws[:, 1] - math.pi + math.pi) % (2 * math.pi) - math.pi)
    assert np.quantile(gap, 0.99) < 0.6


def test_wrapped_density_is_continuous_across_the_cut():
    rng = np.random.default_rng(0)
    data = np.c_[_wrapped_cluster(300, math.pi, 0.3, rng)]
    kde = AffordanceKDE(data, [True], 0.5)
    lo, hi = kde.logpdf(np.array([[-math.pi + 1e-6]])), kde.logpdf(np.array([[math.pi - 1e-6]]))
    assert lo == pytest.approx(hi, abs=1e-3)


def test_too_few_points_is_a_clear_error():
    with pytest.raises(KDEError, match="cannot support"):
        AffordanceKDE(np.zeros((3, 3)), [False, False, True], 0.5)


def test_log_likelihood_selection_scores_every_candidate_and_reports_scott():
    rng = np.random.default_rng(0)
    data = np.c_[rng.normal(0, 1, 150), rng.normal(0, 1, 150)]
    sel = select_bandwidth(data, [False, False])
    assert len(sel.scores) == len(sel.multipliers) == len(sel.loglik)
    assert sel.scott_factor == pytest.approx(scott_factor(150, 2))
    assert sel.factor == pytest.approx(sel.multiplier * sel.scott_factor)
    assert sel.scores[sel.multipliers.index(sel.multiplier)] == max(sel.scores)
    assert sel.scott_score is not None and sel.scott_score <= max(sel.scores)
    assert "log-likelihood" in sel.criterion


def test_success_criterion_picks_the_best_measured_rate():
    rng = np.random.default_rng(0)
    data = rng.normal(0, 1, (60, 2))
    scott = scott_factor(60, 2)
    sel = select_bandwidth(data, [False, False], multipliers=(0.2, 0.5, 1.0),
                           success=lambda f: 1.0 if math.isclose(f, 0.5 * scott) else 0.3)
    assert sel.multiplier == 0.5 and sel.scores == (0.3, 1.0, 0.3)
    assert len(sel.loglik) == 3


def test_an_exactly_constant_component_is_held_constant_not_left_to_float_luck():
    # dz when every drop is released at one height: one value, repeated. Values like 0.1 make
    # the column's mean differ from it in the last bit, which is what used to let the fit pass.
    rng = np.random.default_rng(3)
    for value in (0.1, 0.5, 0.3 + 0.45):
        data = rng.normal(size=(40, 4))
        data[:, 3] = value
        kde = AffordanceKDE(data, (False, False, True, False), 0.3)
        draws = kde.sample(200, rng=np.random.default_rng(1))
        assert np.all(draws[:, 3] == value)
        assert np.std(draws[:, 0]) > 0.1  # the other components still spread
        assert np.all(np.isfinite(kde.logpdf(draws[:5])))
        assert np.all(kde.toward_mode(draws[:5], factor=1.0)[:, 3] == value)


def test_a_constant_angle_is_held_at_its_value_too():
    data = np.random.default_rng(4).normal(size=(30, 3))
    data[:, 2] = 3.0
    draws = AffordanceKDE(data, (False, False, True), 0.5).sample(50, rng=np.random.default_rng(0))
    assert np.allclose(draws[:, 2], 3.0, atol=1e-12)
