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
        return GenericSampler(_door_models(Path(models_dir)), world, generic=load_generic(Path(models_dir)))
    raise ConfigError(f"unknown method {method!r} (choose from: {', '.join(METHODS)})")


def _door_models(models_dir: Path) -> dict:
    """The per-cabinet-type open/close models in `models_dir` (none: the generic sampler cannot
    open a cabinet, as the learned one without them)."""
    from afford.affordances.files import load_models
    from afford.affordances.model import ModelError
    from afford.config import load_catalogue

    try:
        models = load_models(models_dir, load_catalogue())
    except ModelError:
        return {}
    return {k: m for k, m in models.items() if k[1] in ("open", "close")}
