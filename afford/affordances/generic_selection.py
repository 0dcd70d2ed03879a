"""Running the generic model's selection stages: counted leave-one-type-out trials in the simulator.

afford.affordances.generic says what is chosen and how it is scored (`selection_fits`,
`select_options`) and imports no simulator; this module runs the trials, so `afford learn
--generic --generic-select-trials N` and the generalization benchmark choose alike. Each stage
validates every candidate on each training type left out of the candidate's fit (`trials` trials
a candidate and type, stream SELECT_PURPOSE, disjoint from the "evaluate" trials every reported
rate uses), and counts them in the model's budget under the stage's name.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence

import numpy as np

from afford.affordances.generic import (
    MODE_CANDIDATES,
    SELECTION_CANDIDATES,
    GenericModel,
    select_options,
    selection_fits,
)

SELECT_PURPOSE = "select-generic"  # the stream of the generic options' validation trials
GENERIC_BATCH = 1
"""Draws per generic resample call in the validation (and the benchmark's) trials. A held-out trial
uses the first draw only, and each draw is the densest of 32 scored under every training type: with
the sampler's default 16 a trial spent 15 of 16 draws' scoring for nothing (0.15 s against the
simulation's 0.01 s). 16 keeps the numbers of the runs before 2026-12-20 (same distribution,
other draws)."""
STAGE_CANDIDATES: dict[str, tuple[dict, ...]] = {"selection": SELECTION_CANDIDATES, "mode": MODE_CANDIDATES}
"""The stages in the order they run: the options (feature bandwidth, concentration, low release),
then the mean shift's kernel on top of the chosen options."""
KEPT = ("sharpen", "frame", "feature_bandwidth", "kernel_multiplier", "concentration", "low_release",
        "mode", "selection", "mode_selection", "release")  # what a later stage keeps of the model before it

SELECT_ACTIONS = ("drop",)
"""The actions whose generic model `afford learn --generic --generic-select-trials N` selects: the
drop, where the options moved held-out success (docs/generalization.md); the pickup's generic
model is at 0.98 against the per-type 0.99 with the defaults, and its stage would cost trials for
no measured gain."""

Mapper = Callable[[Callable, Iterable], Iterable]


def _trial(args) -> tuple[tuple[int, str], tuple[int, int]]:
    from afford.affordances.evaluation import held_out_success
    from afford.affordances.learned import GenericSampler
    from afford.config import WorldConfig, load_catalogue

    c, held, action, model, trials, seed, batch, catalogue = args
    world = WorldConfig()
    sampler = GenericSampler({}, world, generic={action: model}, batch=batch)
    r = held_out_success(sampler, catalogue or load_catalogue(), held, action, trials=trials, seed=seed,
                         world=world, purpose=SELECT_PURPOSE)
    return (c, held), (r.successes, r.trials)


def run_stage(action: str, per_type: Mapping[str, tuple[np.ndarray, np.ndarray]], *, seed: int,
              trials: int, stage: str = "selection", base: GenericModel | None = None,
              budget: Mapping[str, int] | None = None, candidates: Sequence[Mapping] | None = None,
              batch: int = GENERIC_BATCH, mapper: Mapper = map, catalogue=None) -> GenericModel:
    """The generic `action` model over `per_type` (type -> (features, successes), types of
    `catalogue`, default the shipped one)
    whose `stage` options were chosen by leave-one-type-out validation on those types, on top of
    `base`'s options (None: the defaults). `budget` (default: `base`'s) gets the stage's trials.
    `mapper` runs the trials (a process pool's `map`; the result does not depend on it)."""
    candidates = STAGE_CANDIDATES[stage] if candidates is None else candidates
    kept = {} if base is None else {k: getattr(base, k) for k in KEPT}
    budget = dict(base.budget if base is not None and budget is None else budget or {})
    fits = selection_fits(action, per_type, candidates, seed=seed, base=kept)
    results = dict(mapper(_trial, [(c, h, action, m, trials, seed, batch, catalogue) for c, h, m in fits]))
    return select_options(action, per_type, results, candidates, seed=seed, budget=budget, base=kept,
                          stage=stage)


def select_generic(action: str, per_type: Mapping[str, tuple[np.ndarray, np.ndarray]], *, seed: int,
                   trials: int, budget: Mapping[str, int], stages: Sequence[str] = tuple(STAGE_CANDIDATES),
                   batch: int = GENERIC_BATCH, mapper: Mapper = map, catalogue=None) -> GenericModel:
    """The generic model after each of `stages` (in STAGE_CANDIDATES' order), every trial counted."""
    unknown = sorted(set(stages) - set(STAGE_CANDIDATES))
    if unknown or not stages:
        raise ValueError(f"unknown generic selection stages {unknown or '(none)'} "
                         f"(choose from: {', '.join(STAGE_CANDIDATES)})")
    model = None
    for stage in (s for s in STAGE_CANDIDATES if s in stages):
        model = run_stage(action, per_type, seed=seed, trials=trials, stage=stage, base=model,
                          budget=budget if model is None else None, batch=batch, mapper=mapper,
                          catalogue=catalogue)
    return model
