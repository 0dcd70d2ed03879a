"""The parameters an action's affordance model is learned over, and the frame they are in."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np


def identity(x: np.ndarray) -> np.ndarray:
    return np.array(x, dtype=float, copy=True)


@dataclass(frozen=True)
class ActionSpace:
    """The KDE is fitted on `features`, an invertible re-expression of the parameters with unit
    Jacobian (so densities are unchanged); model files store the parameters themselves."""

    action: str
    params: tuple[str, ...]
    angular: tuple[bool, ...]
    frame: str
    features: tuple[str, ...]
    feature_map: str
    to_features: Callable[[np.ndarray], np.ndarray] = identity
    from_features: Callable[[np.ndarray], np.ndarray] = identity

    @property
    def dimension(self) -> int:
        return len(self.params)
