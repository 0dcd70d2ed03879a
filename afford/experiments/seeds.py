"""Scene seeds. Run r of cell (task, distractors) gets a seed derived from the experiment seed by
:func:`afford.seeding.derive_seed`, keyed on (task, distractors, r) — never on the method, so both methods
see the same scenes and the comparison is paired. Seeds are stable across numpy versions (the
SeedSequence hashing is specified) and independent of the order or number of episodes planned.
"""

from __future__ import annotations

from afford.seeding import derive_seed


def episode_seed(experiment_seed: int, task: int, distractors: int, run: int) -> int:
    """The scene seed of run `run` of cell (task, distractors): a non-negative 63-bit integer."""
    for name, value in (
        ("experiment_seed", experiment_seed),
        ("task", task),
        ("distractors", distractors),
        ("run", run),
    ):
        if int(value) < 0:
            raise ValueError(f"{name} must be >= 0, got {value}")
    return derive_seed(experiment_seed, task, distractors, run)
