"""Balanced target types: over a cell's runs, every eligible target type appears equally often.

Run r of a cell (task, distractors) gets type ``order[r mod K]`` of the task config's K `targets`,
where `order` is a permutation drawn from the experiment seed and the cell alone. It does not
depend on the method, so run r is the same scene with the same target for every method (paired),
and per-type rates have equal n (to within one) in every cell.
"""

from __future__ import annotations

import numpy as np

from afford.seeding import derive_seed
from afford.tasks.config import TaskConfig

_PURPOSE = 7  # keys this permutation's seed apart from the scene seeds (derive_seed(seed, t, d, r))


def target_order(config: TaskConfig, *, experiment_seed: int, distractors: int) -> tuple[str, ...]:
    """The cell's permutation of the config's target types."""
    seed = derive_seed(experiment_seed, _PURPOSE, config.task, distractors)
    gen = np.random.Generator(np.random.PCG64(seed))
    types = list(dict.fromkeys(config.targets))
    return tuple(types[i] for i in gen.permutation(len(types)))


def balanced_target(config: TaskConfig, *, experiment_seed: int, distractors: int, run: int) -> str:
    """The target type of run `run` of the cell."""
    order = target_order(config, experiment_seed=experiment_seed, distractors=distractors)
    return order[run % len(order)]
