"""The samplers by method name: the one place `--method hand|careful|learned|learned-generic` is resolved."""

from __future__ import annotations

from pathlib import Path

from afford.affordances.base import AffordanceSampler
from afford.config import ConfigError, WorldConfig

METHODS = ("hand", "careful", "learned", "learned-generic")


def make_sampler(method: str, *, world: WorldConfig, models_dir: Path | str | None = None) -> AffordanceSampler:
    if method == "hand":
        from afford.affordances.hand import HandSampler

        return HandSampler(world)
    if method == "careful":
        from afford.affordances.careful import CarefulSampler

        return CarefulSampler(world)
    if method == "learned":
        from afford.affordances.files import load_models
        from afford.affordances.learned import LearnedSampler
        from afford.config import load_catalogue

        if models_dir is None:
            raise ConfigError("the learned method needs a models directory")
        return LearnedSampler(load_models(Path(models_dir), load_catalogue()), world)
    if method == "learned-generic":
        from afford.affordances.generic import load_generic
        from afford.affordances.learned import GenericSampler

        if models_dir is None:
            raise ConfigError("the learned-generic method needs a models directory")
        return GenericSampler({}, world, generic=load_generic(Path(models_dir)))
    raise ConfigError(f"unknown method {method!r} (choose from: {', '.join(METHODS)})")
