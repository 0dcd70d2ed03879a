"""Every seed and random stream of a run, derived in one place.

A run has one integer seed per episode (its scene seed) and one for learning. Each consumer draws
from its own named stream, so adding draws to one never shifts another:

- ``scene``: the scene generator of a task (:func:`rng`\\ ``(Stream.SCENE, seed, task)``);
- ``world``: the simulator's release noise in an episode;
- ``sampler``: the streams' and samplers' draws in an episode;
- ``collection``: one (object type, action, purpose) of learning, where purpose is "collect",
  "select" or "evaluate" (:func:`rng`\\ ``(Stream.COLLECTION, seed, type, action, purpose)``).

The world and sampler streams depend on the scene seed and the task alone, never on the method,
so both methods meet the same release noise in the same scene: the comparison is paired.

The derivations are those the recorded results were made with (``SeedSequence`` entropy
``[seed, task, 0]`` for scenes, ``[seed, task, 1]`` spawned in two for world and sampler, names
hashed with SHA-256 for collection), so the baselines stay valid. SeedSequence hashing is
specified by numpy, so streams are stable across numpy versions.
"""

from __future__ import annotations

import hashlib
from enum import StrEnum

import numpy as np


class Stream(StrEnum):
    SCENE = "scene"
    WORLD = "world"
    SAMPLER = "sampler"
    COLLECTION = "collection"


_EPISODE_PURPOSE = {Stream.SCENE: 0, Stream.WORLD: 1, Stream.SAMPLER: 1}
_EPISODE_CHILD = {Stream.WORLD: 0, Stream.SAMPLER: 1}


def name_key(name: str) -> int:
    """A stable 64-bit integer for a name (so seeds do not depend on Python's hash salt)."""
    return int.from_bytes(hashlib.sha256(name.encode()).digest()[:8], "little")


def seed_sequence(stream: Stream | str, seed: int, *keys: int | str) -> np.random.SeedSequence:
    """The SeedSequence of `stream` for `seed` and its keys: (task,) for the episode streams,
    (object type, action, purpose) for collection."""
    stream = Stream(stream)
    if stream is Stream.COLLECTION:
        if len(keys) != 3:
            raise ValueError("the collection stream is keyed by (object type, action, purpose)")
        return np.random.SeedSequence([int(seed), *(name_key(str(k)) for k in keys)])
    if len(keys) != 1:
        raise ValueError(f"the {stream.value} stream is keyed by the task alone")
    base = np.random.SeedSequence([int(seed), int(keys[0]), _EPISODE_PURPOSE[stream]])
    if stream is Stream.SCENE:
        return base
    return base.spawn(2)[_EPISODE_CHILD[stream]]


def rng(stream: Stream | str, seed: int, *keys: int | str) -> np.random.Generator:
    """A fresh Generator on `stream` (see :func:`seed_sequence`)."""
    return np.random.Generator(np.random.PCG64(seed_sequence(stream, seed, *keys)))


def derive_seed(base: int, *keys: int) -> int:
    """A non-negative 63-bit seed derived from `base` and non-negative integer keys (the scene
    seed of run r of cell (task, distractors) is ``derive_seed(experiment_seed, task, d, r)``)."""
    sequence = np.random.SeedSequence(entropy=int(base), spawn_key=tuple(int(k) for k in keys))
    return int(sequence.generate_state(1, dtype=np.uint64)[0] >> np.uint64(1))
