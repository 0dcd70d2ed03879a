"""Shared fixtures: small real-pybullet models, learned once per test session."""

from __future__ import annotations

import pytest

from afford.config import WorldConfig, load_catalogue


@pytest.fixture(scope="session")
def catalogue():
    return load_catalogue()


# The world these tests' figures were established in: the hand reaching down to 0.1 m and up to
# 1.4 m (the world before AI2-Thor's hand limits, afford.config.WorldConfig). They test the learning
# machinery (grip recovery, invariance, determinism), which a world parameter should not decide;
# what learning buys in the default world is for the experiments to measure.
LOW_HAND = {"min_hand_height": 0.1, "max_hand_height": 1.4, "release_spin_noise": 0.1}


@pytest.fixture(scope="session")
def world():
    return WorldConfig(**LOW_HAND)


@pytest.fixture(scope="session")
def learned_models(catalogue, world):
    """Drop models of cube, plank and slab and the cube's pickup model, 200 attempts each."""
    from afford.affordances.models import learn_model

    keys = [("cube", "drop"), ("plank", "drop"), ("slab", "drop"), ("cube", "pickup")]
    return {
        (t, a): learn_model(catalogue, t, a, attempts=200, seed=0, world=world, select_trials=60)
        for t, a in keys
    }
