"""Moved to :mod:`afford.tasks.scenes` (the builder) and afford/tasks/*.py (each task's generator);
these names stay importable from here."""

from afford.tasks.registry import generate
from afford.tasks.scenes import SceneBuilder, SceneError

__all__ = ["SceneBuilder", "SceneError", "generate"]
