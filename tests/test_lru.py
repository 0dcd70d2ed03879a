"""The bounded least-recently-used cache behind the occupancy grids and the KDEs' mode tables."""

import pytest

from afford.lru import LRUCache


def test_a_kept_value_is_returned_without_making_it_again():
    cache, made = LRUCache(2), []
    make = lambda key: lambda: made.append(key) or key.upper()  # noqa: E731
    assert cache.get("a", make("a")) == "A"
    assert cache.get("a", make("a")) == "A"
    assert made == ["a"]


def test_the_least_recently_used_value_is_dropped_beyond_the_size():
    cache, made = LRUCache(2), []
    make = lambda key: lambda: made.append(key) or key  # noqa: E731
    for key in ("a", "b", "a", "c"):  # "b" is the least recently used when "c" arrives
        cache.get(key, make(key))
    assert len(cache) == 2
    cache.get("a", make("a"))
    cache.get("b", make("b"))
    assert made == ["a", "b", "c", "b"]


def test_a_cache_keeps_at_least_one_value():
    with pytest.raises(ValueError, match="at least one"):
        LRUCache(0)
