"""Draws moved to the mode of the landings' density (kde.toward_mode, learning.moded)."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest

from afford.affordances.files import model_paths, read_model, save_model
from afford.affordances.kde import AffordanceKDE, scott_factor
from afford.affordances.learning import MODE_CANDIDATES, NO_MODE, moded
from afford.affordances.model import ModelError, ModeSelection, fit_model

DROP_ANGULAR = [False, False, True, False]


def _two_falls(rng: np.random.Generator, n: int = 60) -> np.ndarray:
    """Landings of a type that falls two ways: two tight clusters 0.2 m apart, and a release
    height that never varies (every collection drop is at the hand's lowest height)."""
    xyz = np.r_[rng.normal(0.0, 0.01, (n, 3)) + [0.1, 0.0, 0.0],
                rng.normal(0.0, 0.01, (n, 3)) - [0.1, 0.0, 0.0]]
    return np.c_[xyz, np.full(2 * n, 0.55)]


def test_mean_shift_moves_each_draw_onto_its_own_fall_at_scotts_kernel():
    data = _two_falls(np.random.default_rng(0))
    kde = AffordanceKDE(data, DROP_ANGULAR, 0.2 * scott_factor(data.shape[0], 4))
    draws = kde.sample(200, rng=np.random.default_rng(1))
    moved = kde.toward_mode(draws, factor=scott_factor(data.shape[0], 4))
    side = np.sign(draws[:, 0])
    assert np.all(np.sign(moved[:, 0]) == side)  # local: no draw crosses to the other fall
    for s in (-1.0, 1.0):
        centre = data[np.sign(data[:, 0]) == s, :3].mean(axis=0)
        near = np.abs(moved[side == s, :3] - centre).max(axis=1) < 0.01
        assert near.mean() > 0.9  # (a lone landing 2 sd out is a mode of its own)
        assert moved[side == s, 0].std() < 0.5 * draws[side == s, 0].std()


def test_a_wide_kernel_merges_the_two_falls_into_one_pose_between_them():
    data = _two_falls(np.random.default_rng(2))
    kde = AffordanceKDE(data, DROP_ANGULAR, 0.2 * scott_factor(data.shape[0], 4))
    moved = kde.toward_mode(kde.sample(50, rng=np.random.default_rng(3)),
                            factor=8 * scott_factor(data.shape[0], 4))
    assert np.abs(moved[:, 0]).max() < 0.02


def test_a_component_with_no_spread_keeps_its_value_and_decides_nothing():
    data = _two_falls(np.random.default_rng(4))
    kde = AffordanceKDE(data, DROP_ANGULAR, 0.2 * scott_factor(data.shape[0], 4))
    moved = kde.toward_mode(kde.sample(20, rng=np.random.default_rng(5)), factor=scott_factor(120, 4))
    assert np.all(np.isfinite(moved)) and np.allclose(moved[:, 3], 0.55)


def test_mean_shift_sees_headings_across_the_cut_as_one_cluster():
    rng = np.random.default_rng(6)
    yaw = np.r_[np.pi - np.abs(rng.normal(0, 0.02, 30)), -np.pi + np.abs(rng.normal(0, 0.02, 30))]
    data = np.c_[rng.normal(0, 0.01, (60, 2)), yaw, np.full(60, 0.5)]
    kde = AffordanceKDE(data, DROP_ANGULAR, 0.3 * scott_factor(60, 4))
    moved = kde.toward_mode(kde.sample(40, rng=np.random.default_rng(7)), factor=scott_factor(60, 4))
    assert np.all(np.abs(np.abs(moved[:, 2]) - np.pi) < 0.03)  # at the cut, not pulled to 0


def test_mean_shift_draws_nothing_and_refuses_a_kernel_of_zero():
    data = _two_falls(np.random.default_rng(8))
    kde = AffordanceKDE(data, DROP_ANGULAR, 0.2 * scott_factor(120, 4))
    x = kde.sample(10, rng=np.random.default_rng(9))
    assert np.array_equal(kde.toward_mode(x, factor=0.5), kde.toward_mode(x, factor=0.5))
    with pytest.raises(ValueError, match="positive"):
        kde.toward_mode(x, factor=0.0)


def _cube_model(catalogue, world, n=60):
    rng = np.random.default_rng(10)
    data = np.c_[rng.normal(-0.45, 0.02, n), rng.normal(0, 0.02, n), rng.normal(0, 0.03, n),
                 rng.uniform(0.6, 0.7, n)]
    model = fit_model("cube", "drop", data, n, seed=0, catalogue=catalogue, world=world)
    return replace(model, sharpen=1)


def test_a_model_with_a_mode_draws_less_scatter_than_without(catalogue, world):
    model = _cube_model(catalogue, world)
    plain = model.sample(300, rng=np.random.default_rng(11))
    mode = ModeSelection(2.0, 2.0 * scott_factor(model.n_successes, 4))
    moved = replace(model, mode=mode).sample(300, rng=np.random.default_rng(11))
    assert moved[:, 0].std() < 0.5 * plain[:, 0].std()


def test_moded_counts_every_candidates_trials_and_records_its_choice(catalogue, world, tmp_path):
    model = _cube_model(catalogue, world)
    chosen = moded(model, catalogue, select_trials=6, seed=0, world=world)
    assert chosen.budget == {**model.budget, "mode": 6 * len(MODE_CANDIDATES)}
    assert chosen.interactions == model.interactions + 6 * len(MODE_CANDIDATES)
    m = chosen.mode
    assert m.multipliers == MODE_CANDIDATES and len(m.scores) == len(MODE_CANDIDATES)
    best = max(m.scores)
    assert m.multiplier == max(c for c, r in zip(MODE_CANDIDATES, m.scores, strict=True) if r == best)
    assert m.trials == 6
    assert m.factor == pytest.approx(m.multiplier * scott_factor(model.n_successes, 4))
    again = moded(model, catalogue, select_trials=6, seed=0, world=world)
    assert again.mode == chosen.mode  # the same seed, the same trials, the same choice
    save_model(chosen, tmp_path)
    info = json.loads(model_paths(tmp_path, "cube", "drop")[1].read_text())
    assert info["mode"] == m.to_json() and info["budget"]["mode"] == 6 * len(MODE_CANDIDATES)
    assert read_model(tmp_path, "cube", "drop").mode == m


class _EqualScorer:
    """Every candidate succeeds equally often (a tie), without running a trial."""

    def __init__(self, *args, trials, **kwargs):
        self.simulated = 0
        self.trials = trials

    def __call__(self, model):
        self.simulated += self.trials
        return 0.5


@pytest.mark.parametrize(("ties", "expected"), [("larger", max(MODE_CANDIDATES)), ("earlier", MODE_CANDIDATES[0])])
def test_equally_successful_mean_shift_kernels_go_to_the_tie_rule(catalogue, world, monkeypatch, ties, expected):
    import afford.affordances.evaluation as evaluation

    monkeypatch.setattr(evaluation, "SuccessScorer", _EqualScorer)
    model = _cube_model(catalogue, world)
    chosen = moded(model, catalogue, select_trials=4, seed=0, world=world, ties=ties)
    assert chosen.mode.multiplier == expected
    assert chosen.budget["mode"] == 4 * len(MODE_CANDIDATES)


def test_an_unknown_tie_rule_is_refused(catalogue, world):
    with pytest.raises(ValueError, match="unknown mode ties"):
        moded(_cube_model(catalogue, world), catalogue, select_trials=4, seed=0, world=world, ties="random")


def test_no_mode_candidates_cost_no_trial_and_change_nothing(catalogue, world):
    model = _cube_model(catalogue, world)
    assert moded(model, catalogue, select_trials=6, seed=0, world=world, candidates=NO_MODE) is model


def test_a_file_from_before_the_mode_loads_with_draws_used_as_drawn(catalogue, world, tmp_path):
    model = _cube_model(catalogue, world)
    save_model(model, tmp_path)
    meta = model_paths(tmp_path, "cube", "drop")[1]
    info = json.loads(meta.read_text())
    del info["mode"]
    meta.write_text(json.dumps(info))
    back = read_model(tmp_path, "cube", "drop")
    assert back.mode is None
    rng = lambda: np.random.default_rng(12)  # noqa: E731
    assert np.array_equal(back.sample(8, rng=rng()), model.sample(8, rng=rng()))


def test_a_file_with_a_negative_mean_shift_kernel_is_refused(catalogue, world, tmp_path):
    model = replace(_cube_model(catalogue, world), mode=ModeSelection(1.0, 0.3))
    save_model(model, tmp_path)
    meta = model_paths(tmp_path, "cube", "drop")[1]
    info = json.loads(meta.read_text())
    info["mode"]["factor"] = -0.3
    meta.write_text(json.dumps(info))
    with pytest.raises(ModelError, match="factor"):
        read_model(tmp_path, "cube", "drop")


def test_the_kde_density_is_scipys_wrapped_density():
    from scipy.special import logsumexp

    rng = np.random.default_rng(13)
    data = np.c_[rng.normal(0, 0.02, (80, 2)), rng.normal(3.1, 0.05, 80), rng.normal(0.5, 0.01, 80)]
    kde = AffordanceKDE(data, DROP_ANGULAR, 0.2 * scott_factor(80, 4))
    x = kde.sample(64, rng=rng)
    u = kde._to_linear(x)
    ref = logsumexp(np.stack([kde._kde.logpdf((u + s).T) for s in kde._shifts]), axis=0)
    assert np.allclose(kde.logpdf(x), ref, rtol=0, atol=1e-9)
