"""The mean shift's data modes are computed once per data and kernel, across KDE objects."""

from __future__ import annotations

import numpy as np

from afford.affordances import kde as kde_module
from afford.affordances.kde import AffordanceKDE, scott_factor
from afford.lru import LRUCache

ANGULAR = [False, False, True]


def _data(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.c_[rng.normal(0.0, 0.05, (40, 2)), rng.normal(3.0, 0.2, 40)]


def test_a_fresh_kde_on_the_same_data_reuses_the_modes_and_moves_draws_identically(monkeypatch):
    data = _data(0)
    factor = scott_factor(40, 3)
    first = AffordanceKDE(data, ANGULAR, 0.2 * factor)
    draws = first.sample(50, rng=np.random.default_rng(1))
    expected = first.toward_mode(draws, factor=factor)
    computed = []
    original = AffordanceKDE._data_modes

    def counting(self, *args):
        computed.append(args)
        return original(self, *args)

    monkeypatch.setattr(AffordanceKDE, "_data_modes", counting)
    again = AffordanceKDE(data.copy(), ANGULAR, 0.2 * factor)  # a new object, as an episode loads it
    assert np.array_equal(again.toward_mode(draws, factor=factor), expected)
    assert computed == []
    other = AffordanceKDE(_data(1), ANGULAR, 0.2 * factor)  # other data: its own modes
    other.toward_mode(draws, factor=factor)
    assert len(computed) == 1


def test_the_shared_modes_are_bounded(monkeypatch):
    monkeypatch.setattr(kde_module, "_MODES", LRUCache(2))
    for seed in range(4):
        kde = AffordanceKDE(_data(seed), ANGULAR, 0.3)
        kde.toward_mode(_data(seed)[:3], factor=0.5)
    assert len(kde_module._MODES) == 2
