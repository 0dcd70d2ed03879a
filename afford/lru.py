"""A small least-recently-used cache: the geometry's occupancy grids and the KDEs' mean-shift
tables are deterministic functions of their keys, built often and reused, and must not grow
without bound in a long evaluation."""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Callable, Hashable
from typing import Generic, TypeVar

V = TypeVar("V")


class LRUCache(Generic[V]):
    """At most `size` values; `get(key, make)` returns the kept value or makes, keeps and
    returns `make()`, dropping the least recently used one beyond `size`."""

    def __init__(self, size: int) -> None:
        if size < 1:
            raise ValueError(f"an LRU cache keeps at least one value, not {size}")
        self.size = int(size)
        self._values: OrderedDict[Hashable, V] = OrderedDict()

    def get(self, key: Hashable, make: Callable[[], V]) -> V:
        if key in self._values:
            self._values.move_to_end(key)
            return self._values[key]
        value = make()
        self._values[key] = value
        if len(self._values) > self.size:
            self._values.popitem(last=False)
        return value

    def __contains__(self, key: Hashable) -> bool:
        return key in self._values

    def __len__(self) -> int:
        return len(self._values)

    def clear(self) -> None:
        self._values.clear()
