"""What a worker loads once and every episode it runs shares: configs, models, a physics client.

An evaluation runs hundreds of episodes in a few long-lived worker processes. Before this cache,
each episode re-read and re-validated the object catalogue twice (about 40 ms each on a quiet
core), its task config, and for the learned method every model file, and connected a fresh
pybullet client (about 50 ms). None of that depends on the episode, so a worker now does it once:

- the catalogue and task configs are frozen pydantic models, cached by file path and the file's
  (mtime, size), so an edited file is read again;
- learned models are frozen too (`AffordanceModel`), cached by models directory and the
  (name, mtime, size) of every file in it; each episode still gets a **fresh sampler** built
  from them, so no sampler state crosses episodes;
- the physics client is reused (:class:`afford.sim.world.PhysicsClient`): a World built on it
  removes the previous World's bodies and constraints and keeps the loaded shapes (a mesh type's
  shapes cost 1-125 ms to load), and its bodies get the ids a new connection gives (tested
  bit-identical to a World on a new connection).

An episode's result therefore does not depend on what the worker ran before (tested:
an episode run after others in one process equals the same episode run alone).
"""

from __future__ import annotations

import functools
import os
from pathlib import Path

from afford.config import CONFIG_DIR, Catalogue, WorldConfig, load_catalogue
from afford.tasks.config import TaskConfig, load_task


def _signature(path: Path) -> tuple[str, int, int]:
    stat = path.stat()
    return str(path.resolve()), stat.st_mtime_ns, stat.st_size


def _dir_signature(directory: Path) -> tuple:
    entries = sorted(os.scandir(directory), key=lambda e: e.name)
    return (str(directory.resolve()),
            tuple((e.name, e.stat().st_mtime_ns, e.stat().st_size) for e in entries if e.is_file()))


@functools.lru_cache(maxsize=4)
def _catalogue_at(signature: tuple) -> Catalogue:
    return load_catalogue(signature[0])


@functools.lru_cache(maxsize=32)
def _task_at(signature: tuple, catalogue_signature: tuple) -> TaskConfig:
    return load_task(signature[0], _catalogue_at(catalogue_signature))


@functools.lru_cache(maxsize=4)
def _models_at(signature: tuple, catalogue_signature: tuple) -> dict:
    from afford.affordances.files import load_models

    return load_models(Path(signature[0]), _catalogue_at(catalogue_signature))


def _shipped() -> tuple:
    return _signature(CONFIG_DIR / "objects.yaml")


def catalogue() -> Catalogue:
    """The shipped object catalogue, read once per process while its file is unchanged."""
    return _catalogue_at(_shipped())


def task_config(path: Path | str) -> TaskConfig:
    """A task config checked against the shipped catalogue, read once per process while unchanged."""
    return _task_at(_signature(Path(path)), _shipped())


def sampler(method: str, *, world: WorldConfig, models_dir: Path | str | None):
    """A new sampler of `method`. The learned method's models are read once per process (per
    directory, while its files are unchanged); the sampler around them is new every time."""
    from afford.affordances.registry import make_sampler

    if method == "learned" and models_dir is not None and Path(models_dir).is_dir():
        from afford.affordances.learned import LearnedSampler

        return LearnedSampler(_models_at(_dir_signature(Path(models_dir)), _shipped()), world)
    return make_sampler(method, world=world, models_dir=models_dir)


@functools.lru_cache(maxsize=1)
def physics_client():
    """This process's reusable pybullet connection (see afford.sim.world.PhysicsClient)."""
    from afford.sim.world import PhysicsClient

    return PhysicsClient()


def clear() -> None:
    """Forget everything cached (tests)."""
    for cached in (_catalogue_at, _task_at, _models_at):
        cached.cache_clear()
