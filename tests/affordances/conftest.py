"""Shared fixtures: small real-pybullet models, learned once per test session."""

from __future__ import annotations

import pytest

from afford.config import WorldConfig, load_catalogue


@pytest.fixture(scope="session")
def catalogue():
    return load_catalogue()


@pytest.fixture(scope="session")
def world():
    return WorldConfig()


@pytest.fixture(scope="session")
def learned_models(catalogue, world):
    """Drop models of cube, plank and slab and the cube's pickup model, 200 attempts each."""
    from afford.affordances.models import learn_model

    keys = [("cube", "drop"), ("plank", "drop"), ("slab", "drop"), ("cube", "pickup")]
    return {
        (t, a): learn_model(catalogue, t, a, attempts=200, seed=0, world=world, select_trials=60)
        for t, a in keys
    }
