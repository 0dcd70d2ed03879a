"""Naming Python values as PDDL objects (and back)."""

from __future__ import annotations

import re
from typing import Any

import numpy as np

_NAME = re.compile(r"^[a-z][a-z0-9_-]*$")


def value_key(value: Any) -> tuple:
    """A dictionary key for any value: content for arrays and hashables, identity otherwise."""
    if isinstance(value, np.ndarray):
        return ("ndarray", value.dtype.str, value.shape, value.tobytes())
    try:
        hash(value)
    except TypeError:
        return ("id", id(value))
    return (type(value), value)


class ValueTable:
    """Bidirectional map between Python values and PDDL object names.

    - a string that is a domain constant, or a key of ``constant_map``, is that constant;
    - another string that is a valid PDDL name is named by itself (lower-cased) when free;
    - every other value gets a generated name ``v<N>``; placeholders get ``opt-<stream>-<N>``.
    """

    def __init__(self, domain_constants: dict[str, str], constant_map: dict[str, Any]):
        self._by_key: dict[tuple, str] = {}
        self._values: dict[str, Any] = {}
        self._keep: list[Any] = []  # keeps identity-keyed values alive
        self._counter = 0
        self.placeholders: set[str] = set()
        self.constants: set[str] = set()
        for name in domain_constants:
            self._values[name] = name
            self.constants.add(name)
        for name, value in constant_map.items():
            lname = str(name).lower()
            self._values[lname] = value
            self.constants.add(lname)
            self._by_key.setdefault(value_key(value), lname)

    def name_of(self, value: Any) -> str:
        if isinstance(value, str):
            lowered = value.lower()
            if lowered in self.constants:
                return lowered
        # value_key's keys, made inline for the two commonest kinds (a problem's init facts
        # name each object and pose several times)
        kind = type(value)
        if kind is str:
            key: tuple = (str, value)
        elif kind is np.ndarray:
            key = ("ndarray", value.dtype.str, value.shape, value.tobytes())
        else:
            key = value_key(value)
        name = self._by_key.get(key)
        if name is not None:
            return name
        if isinstance(value, str) and _NAME.match(value.lower()) and value.lower() not in self._values:
            name = value.lower()
        else:
            name = self._fresh("v")
        if key[0] == "id":
            self._keep.append(value)
        self._by_key[key] = name
        self._values[name] = value
        return name

    def placeholder(self, label: str) -> str:
        name = self._fresh(f"opt-{label}-")
        self._values[name] = None
        self.placeholders.add(name)
        return name

    def is_placeholder(self, name: str) -> bool:
        return name in self.placeholders

    def value_of(self, name: str) -> Any:
        return self._values[name]

    def __contains__(self, name: str) -> bool:
        return name in self._values

    def _fresh(self, prefix: str) -> str:
        while True:
            self._counter += 1
            name = f"{prefix}{self._counter}"
            if name not in self._values:
                return name
