"""Held-out success on object types a model never saw: the generic model against the per-type one.

`python -m afford.benchmarks.generalization [--trials 300] [--jobs 2] [--types ...] [--out DIR]`

1. **Training data.** Every catalogue object type's collection per action, as `afford learn`
   makes it by default (DEFAULT_ATTEMPTS attempts, stopped at DEFAULT_ENOUGH successes, the
   drop's heights from its counted height probe: `--drop-heights`), and its perceived features
   (`perceive()` of the type resting alone).
2. **Unseen split.** For each object of the unseen set (afford.sim.random_objects.UNSEEN_INDICES:
   pybullet_data random_urdfs no model saw), on the same held-out trials (stream "evaluate"):
   `hand`, `careful`, the per-type model learned on that type itself with the default budget
   (`learned`), and the generic model fitted on the whole catalogue (`generic`, and each variant
   named in `--variants`).
3. **Leave-one-type-out split.** For each catalogue type: the same samplers, the generic model
   fitted on every *other* catalogue type.
4. **`--select-trials M`** adds `generic-selected`: the generic model whose options
   (afford.affordances.generic.SELECTION_CANDIDATES) leave-one-type-out validation on its own
   training types chose, M counted trials per candidate and type (nested in the leave-one-out
   split: the held-out type is neither trained nor validated on); OUT/selection.csv.
5. **`--mode-trials M`** adds `generic-moded`: the same, for the mean-shift kernel of the draws
   (afford.affordances.generic.MODE_CANDIDATES), on top of the defaults (or of generic-selected);
   the variants `generic-m1` / `generic-m2` fix the kernel instead.
6. **`--splits twin`** (only when named): each unseen object and its twin turned 180 degrees
   about the vertical, which perception cannot tell apart (measure_twin): how much of the
   per-type model's lead a sampler blind to the mesh can reach.

Writes `OUT/generalization.csv` (one row per split, type, action and sampler, with the count of
successes and trials), `OUT/summary.csv` (per split and action: pooled rates, the generic /
per-type ratio, generic vs careful) and prints both as tables with 95% Wilson intervals.
Every draw comes from streams seeded by (seed, type, action, purpose): the same command gives the
same numbers, whatever `--jobs` is.
"""

from __future__ import annotations

import argparse
import csv
import logging
import multiprocessing as mp
import sys
import time
from collections.abc import Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from afford.actions.drop import HEIGHT_SPANS
from afford.affordances.generic import (
    MODE_CANDIDATES,
    OLD_OPTIONS,
    SELECTION_CANDIDATES,
    fit_generic,
    leave_one_out,
    perceived_features,
)
from afford.affordances.generic_selection import GENERIC_BATCH, run_stage
from afford.affordances.learning import (
    DEFAULT_ATTEMPTS,
    DEFAULT_DROP_HEIGHTS,
    DEFAULT_ENOUGH,
    DEFAULT_SELECT_TRIALS,
    perceived_type,
)
from afford.config import Catalogue, WorldConfig, load_catalogue
from afford.experiments.stats import wilson_interval
from afford.sim.random_objects import UNSEEN_INDICES, random_urdf_name, unseen_types, with_objects

log = logging.getLogger(__name__)

ACTIONS = ("drop", "pickup")
SPLITS = ("unseen", "leave-one-out")
EXTRA_SPLITS = ("twin",)  # measured only when named in --splits (see measure_twin)
BASELINES = ("hand", "careful", "learned")
VARIANTS: dict[str, dict] = {
    "generic": {},  # the shipped defaults (afford.affordances.generic)
    "generic-plain": {**OLD_OPTIONS, "sharpen": 1, "frame": "params"},  # the first pass: no sharpening, agent frame
    "generic-s1": {"sharpen": 1},  # hand-point frame, no sharpening
    "generic-s8": {"sharpen": 8},
    "generic-s128": {"sharpen": 128},
    "generic-k01": {"kernel_multiplier": 0.1},
    "generic-k01-s128": {"kernel_multiplier": 0.1, "sharpen": 128},
    "generic-fb1": {"feature_bandwidth": 1.0, "concentration": 0.0},
    "generic-fb025": {"feature_bandwidth": 0.25, "concentration": 0.0},
    "generic-fb1000": {"feature_bandwidth": 1000.0, "concentration": 0.0},  # every type weighted alike
    "generic-old": dict(OLD_OPTIONS),  # the defaults before 2026-12-20 (fb 0.5, no concentration)
    "generic-support": {"release": "support"},  # release heights kept above the support (generic.RELEASES)
    "generic-centre": {"release": "centre"},
    **{f"generic-m{o['mode']:g}": dict(o) for o in MODE_CANDIDATES},  # a fixed mean-shift kernel
    **{f"generic-fb{o['feature_bandwidth']:g}-c{o['concentration']:g}-q{o['low_release']:g}": dict(o)
       for o in SELECTION_CANDIDATES},  # each candidate of the leave-one-type-out selection
}
SELECTED = "generic-selected"
"""The sampler row of the model whose options leave-one-type-out validation on its own training
types chose (--select-trials): what `afford learn --generic` would ship with selection on."""
MODED = "generic-moded"
"""The sampler row of the model whose mean-shift kernel (MODE_CANDIDATES) leave-one-type-out
validation on its own training types chose (--mode-trials), on top of the default options (or of
the selected ones, with --select-trials): what `afford learn --generic --generic-select-trials`
ships."""
DEFAULT_VARIANTS = ("generic", "generic-plain")
FIELDS = ("split", "object_type", "action", "sampler", "successes", "trials", "rate", "low", "high",
          "collection_successes", "attempts", "interactions", "training_types", "feature_gap")


@dataclass(frozen=True)
class Training:
    """One catalogue type's training data for one action: its perceived features and the
    parameters of its collection's successes (Collection.successes())."""

    object_type: str
    action: str
    features: np.ndarray
    successes: np.ndarray
    attempts: int
    heights: int = 0  # the trials of the height probe that chose the drop's heights (0: none ran)


def training_budget(training: Sequence[Training], action: str, leave_out: str | None = None) -> dict:
    """The interactions behind a generic `action` model over `training` (without `leave_out`):
    the collections' attempts and, when any ran, their height probes' trials."""
    mine = [t for t in training if t.action == action and t.object_type != leave_out]
    heights = sum(t.heights for t in mine)
    return {"collection": sum(t.attempts for t in mine), **({"heights": heights} if heights else {})}


def unseen_catalogue(indices: Sequence[int] = UNSEEN_INDICES) -> Catalogue:
    """The shipped catalogue plus the unseen objects (named random_NNN)."""
    return with_objects(load_catalogue(), unseen_types(indices))


def type_collection(catalogue: Catalogue, object_type: str, action: str, *, seed: int, world: WorldConfig,
                    drop_heights: str = DEFAULT_DROP_HEIGHTS, attempts: int = DEFAULT_ATTEMPTS):
    """`object_type`'s collection for `action` exactly as `afford learn` makes it by default: the
    drop's hand heights from `collection_part(action, drop_heights)` ("chosen": the counted
    height probe, in the collection's proposal; "object": the first passes' span, no probe)."""
    from afford.affordances.collection import collect, collection_part

    return collect(catalogue, object_type, action, attempts, seed=seed, world=world, enough=DEFAULT_ENOUGH,
                   part=collection_part(action, drop_heights, catalogue=catalogue, object_type=object_type,
                                        seed=seed, world=world))


def _collect_type(args) -> list[Training]:
    object_type, actions, seed, drop_heights = args
    from afford.affordances.collection import probe_budget

    catalogue, world = load_catalogue(), WorldConfig()
    features = perceived_features(perceived_type(catalogue, object_type, world))
    out = []
    for action in actions:
        data = type_collection(catalogue, object_type, action, seed=seed, world=world,
                               drop_heights=drop_heights)
        out.append(Training(object_type, action, features, data.successes(), data.attempts,
                            probe_budget(data).get("heights", 0)))
    return out


def _cache_path(cache: Path, object_type: str, action: str, seed: int, drop_heights: str) -> Path:
    """The heights are in the name: a cache made at other heights (the runs before 2026-12-20
    wrote TYPE.ACTION.seedS.npz at "object") is never read for these."""
    heights = f".{drop_heights}" if action == "drop" else ""
    return cache / f"{object_type}.{action}{heights}.seed{seed}.npz"


def training_data(types: Sequence[str], actions: Sequence[str], *, seed: int, pool,
                  cache: Path | None = None, drop_heights: str = DEFAULT_DROP_HEIGHTS) -> list[Training]:
    """Every catalogue type's training data, as `afford learn` collects it by default
    (:func:`type_collection`: the drop at `drop_heights`, the shipped "chosen" by default, its
    probe's trials counted in `Training.heights`). `cache` (a folder) keeps it between runs:
    delete it whenever the collection code changes."""
    found: dict[tuple[str, str], Training] = {}
    if cache is not None:
        for t in types:
            for a in actions:
                p = _cache_path(cache, t, a, seed, drop_heights)
                if p.is_file():
                    with np.load(p, allow_pickle=False) as z:
                        found[(t, a)] = Training(t, a, z["features"], z["successes"], int(z["attempts"]),
                                                 int(z["heights"]))
    todo = [t for t in types if any((t, a) not in found for a in actions)]
    for result in pool.map(_collect_type, [(t, tuple(actions), seed, drop_heights) for t in todo]):
        for tr in result:
            found[(tr.object_type, tr.action)] = tr
            if cache is not None:
                cache.mkdir(parents=True, exist_ok=True)
                np.savez(_cache_path(cache, tr.object_type, tr.action, seed, drop_heights),
                         features=tr.features, successes=tr.successes, attempts=tr.attempts,
                         heights=tr.heights)
    return [found[(t, a)] for t in types for a in actions]


def generic_models(training: Sequence[Training], action: str, *, seed: int,
                   variants: Sequence[str], leave_out: str | None = None) -> dict:
    """variant name -> the generic `action` model fitted on `training` (without `leave_out`)."""
    per_type = {t.object_type: (t.features, t.successes) for t in training
                if t.action == action and t.object_type != leave_out}
    budget = training_budget(training, action, leave_out)
    return {v: fit_generic(action, per_type, seed=seed, budget=budget, **VARIANTS[v]) for v in variants}


def selected_model(training: Sequence[Training], action: str, *, seed: int, pool, trials: int,
                   batch: int = GENERIC_BATCH, leave_out: str | None = None, base=None,
                   stage: str = "selection"):
    """The generic `action` model over `training` (without `leave_out`) whose `stage` options (on
    top of `base`'s) were chosen by leave-one-type-out validation on those training types only
    (`trials` counted trials per candidate and type, generic_selection.run_stage): `leave_out` is
    never trained on nor validated on."""
    per_type = {t.object_type: (t.features, t.successes) for t in training
                if t.action == action and t.object_type != leave_out}
    budget = None if base is not None else training_budget(training, action, leave_out)
    return run_stage(action, per_type, seed=seed, trials=trials, stage=stage, base=base, budget=budget,
                     batch=batch, mapper=pool.map)


def selection_rows(split: str, held: str, model, stage: str = "selection") -> list[dict]:
    """One row per candidate of a selected model's choice (what the validation measured)."""
    sel = model.selection if stage == "selection" else model.mode_selection
    return [{"split": split, "held_out": held, "action": model.action, "stage": stage,
             "candidate": ",".join(f"{k}={v:g}" for k, v in o.items()),
             "successes": s, "trials": n, "rate": f"{s / n:.3f}" if n else "",
             "chosen": int(k == sel["chosen"])}
            for k, (o, s, n) in enumerate(zip(sel["candidates"], sel["successes"], sel["trials"],
                                              strict=True))]


SELECTION_FIELDS = ("split", "held_out", "action", "stage", "candidate", "successes", "trials", "rate", "chosen")


@dataclass(frozen=True)
class Spent:
    """What a sampler that could not be fitted spent (its row still counts its interactions)."""

    interactions: int


def budget_samplers(catalogue, object_type: str, action: str, prior, *, budgets: Sequence[int],
                    seed: int, batch: int = GENERIC_BATCH) -> dict:
    """For each k of `budgets`, three samplers that spend k interactions on the object (name ->
    (sampler, its model)):

    - `generic-adapt{k}`: the generic `prior` adapted by k random attempts at the object, made
      as `afford learn` collects, at the "object" release heights with no height probe (a
      resting landing is a success relative to where it came to
      rest: the object's own topple offset), which join the mixture as one more type
      (afford.affordances.generic.adapted); `generic-adapt{k}-rescaled` is the same with the
      features' spread recomputed with the object's row (the model before 2026-12-20);
    - `own{k}`: the same mixture over those k attempts alone (no prior): the per-type density at
      budget k, with the generic model's sharpening and kernels;
    - `learned{k}`: the per-type pipeline on those k attempts with one validation trial per
      candidate (its bandwidth, sharpening and mode stages: 10-12 trials more than k, counted in
      its `interactions`). Where it cannot be fitted (fewer than d + 2 successes, or KDEError: a
      few successes of one release height are a singular covariance for gaussian_kde) it cannot
      drop, and its row is 0."""
    from afford.affordances.collection import collect
    from afford.affordances.generic import adapted
    from afford.affordances.kde import KDEError
    from afford.affordances.learned import GenericSampler, LearnedSampler
    from afford.affordances.learning import learn_model
    from afford.affordances.model import ModelError

    world = WorldConfig()
    features = perceived_features(perceived_type(catalogue, object_type, world))
    out = {}
    full = collect(catalogue, object_type, action, max(budgets), seed=seed, world=world)
    for k in budgets:
        data = full.prefix(k)  # a collection stopped at k attempts is the first k of a longer one
        for suffix, rescale in (("", False), ("-rescaled", True)):
            model = adapted(prior, features, data.successes(), trials=data.attempts, rescale=rescale)
            out[f"generic-adapt{k}{suffix}"] = (GenericSampler({}, world, generic={action: model}, batch=batch),
                                                model)
        try:
            own = fit_generic(action, {object_type: (features, data.successes())}, seed=seed,
                              budget={"collection": data.attempts})
            out[f"own{k}"] = (GenericSampler({}, world, generic={action: own}, batch=batch), own)
        except ModelError:
            out[f"own{k}"] = (GenericSampler({}, world, generic={}), Spent(data.attempts))
        try:
            mine = learn_model(catalogue, object_type, action, attempts=k, seed=seed, world=world,
                               select_trials=1, collection=data)
            out[f"learned{k}"] = (LearnedSampler({(object_type, action): mine}, world), mine)
        except KDEError:
            out[f"learned{k}"] = (LearnedSampler({}, world), Spent(data.attempts))
    return out


TWIN = "-r180"
"""The suffix of an unseen object's twin: the same mesh turned 180 degrees about the vertical
(:func:`twin_type`)."""


def twin_type(index: int):
    """random_urdfs/`index` as the unseen set has it, turned 180 degrees about the vertical
    through its box centre (ObjectType.upright): the same physics, rotated. Its box, shape and
    pivot (at the box centre) are the original's, so perception cannot tell the two apart: every
    perception-conditioned sampler draws alike for both, while a mesh that topples its own way
    topples the other way in the object's frame."""
    import math

    from afford.config import ObjectType
    from afford.sim.random_objects import unseen_type

    base = unseen_type(index).model_dump(exclude={"size"})
    return ObjectType(**{**base, "upright": (0.0, 0.0, math.pi)})


def twin_catalogue(indices: Sequence[int]) -> Catalogue:
    """The unseen catalogue of `indices` plus each one's twin (named random_NNN-r180)."""
    return with_objects(unseen_catalogue(indices),
                        {random_urdf_name(i) + TWIN: twin_type(i) for i in indices})


def measure_twin(index: int, generic: Mapping[str, object], *, trials: int, seed: int, attempts: int = 50,
                 batch: int = GENERIC_BATCH) -> list[dict]:
    """Rows (split "twin") bounding what a sampler blind to the mesh can do on unseen object
    `index` (A) and its twin A' (:func:`twin_type`): `own{k}` (the mixture over k attempts at the
    object itself, budget_samplers' own{k}) on A and on A', and `own{k}-twin`: the other one's
    on each (A's model on A', A''s on A), plus the generic model on both (the same features: the
    same draws). Why: any sampler conditioned on perception gives A and A' the same
    distribution of object-frame draws, so its mean success over the pair is at most half the
    best of q_A + q_A' at one draw; where the own models fail on the twin (disjoint success
    regions), that is about half what knowing the mesh gives."""
    from afford.affordances.collection import collect
    from afford.affordances.evaluation import held_out_success
    from afford.affordances.learned import GenericSampler
    from afford.affordances.model import ModelError

    catalogue, world = twin_catalogue((index,)), WorldConfig()
    names = (random_urdf_name(index), random_urdf_name(index) + TWIN)
    features = {n: perceived_features(perceived_type(catalogue, n, world)) for n in names}
    own = {}
    for n in names:
        data = collect(catalogue, n, "drop", attempts, seed=seed, world=world)
        try:
            own[n] = fit_generic("drop", {n: (features[n], data.successes())}, seed=seed,
                                 budget={"collection": data.attempts})
        except ModelError:
            own[n] = None
    rows = []
    for n, other in (names, names[::-1]):
        samplers = {f"own{attempts}": own[n], f"own{attempts}-twin": own[other], "generic": generic["generic"]}
        for name, model in samplers.items():
            sampler = GenericSampler({}, world, generic={"drop": model} if model is not None else {}, batch=batch)
            r = held_out_success(sampler, catalogue, n, "drop", trials=trials, seed=seed, world=world)
            rows.append(_success_row("twin", n, "drop", name, r, collection_successes="", attempts="",
                                     interactions=model.interactions if model is not None else "",
                                     training_types=len(model.types) if model is not None else "",
                                     feature_gap=f"{float(np.max(np.abs(features[n] - features[other]))):.2e}"))
    return rows


def _twin(args) -> list[dict]:
    index, generic, kwargs = args
    return measure_twin(index, generic, **kwargs)


def measure_cell(split: str, object_type: str, action: str, generic: Mapping[str, object], *,
                 trials: int, seed: int, indices: Sequence[int] = UNSEEN_INDICES,
                 attempts: int = DEFAULT_ATTEMPTS, select_trials: int = DEFAULT_SELECT_TRIALS,
                 baselines: bool = True, batch: int = GENERIC_BATCH, budgets: Sequence[int] = (),
                 drop_heights: str = DEFAULT_DROP_HEIGHTS) -> list[dict]:
    """One row per sampler: held-out success of `object_type` at `action` for hand, careful, the
    per-type model learned on it (the default budget unless `attempts` / `select_trials` say; its
    collection as `afford learn` makes it, :func:`type_collection` at `drop_heights`),
    each generic model in `generic` (`baselines` False: the generic models only, no learning) and,
    for each k of `budgets`, the generic model adapted by k trials on the object and the per-type
    model of k attempts (budget_samplers; the prior is `generic["generic"]`)."""
    from afford.affordances.careful import CarefulSampler
    from afford.affordances.evaluation import held_out_success
    from afford.affordances.hand import HandSampler
    from afford.affordances.learned import GenericSampler, LearnedSampler
    from afford.affordances.learning import learn_model

    catalogue = unseen_catalogue(indices) if split == "unseen" else load_catalogue()
    world = WorldConfig()
    samplers, data, model = {}, None, None
    if baselines:
        data = type_collection(catalogue, object_type, action, seed=seed, world=world,
                               drop_heights=drop_heights, attempts=attempts)
        model = learn_model(catalogue, object_type, action, attempts=attempts, seed=seed, world=world,
                            select_trials=select_trials, collection=data, drop_heights=drop_heights)
        samplers = {"hand": HandSampler(world), "careful": CarefulSampler(world),
                    "learned": LearnedSampler({(object_type, action): model}, world)}
    for name, g in generic.items():
        samplers[name] = GenericSampler({}, world, generic={action: g}, batch=batch)
    models = {**({"learned": model} if model is not None else {}), **generic}
    extra = budget_samplers(catalogue, object_type, action, generic["generic"], budgets=budgets,
                            seed=seed, batch=batch) if budgets else {}
    for name, (sampler, m) in extra.items():
        samplers[name], models[name] = sampler, m
    rows = []
    for name, sampler in samplers.items():
        r = held_out_success(sampler, catalogue, object_type, action, trials=trials, seed=seed,
                             world=world)
        m = models.get(name)
        rows.append(_success_row(split, object_type, action, name, r,
                                 collection_successes=int(data.success.sum()) if data is not None else "",
                                 attempts=data.attempts if data is not None else "",
                                 interactions=m.interactions if m is not None else "",
                                 training_types=len(m.types) if hasattr(m, "types") else ""))
    return rows


def _success_row(split: str, object_type: str, action: str, sampler: str, r, **rest) -> dict:
    """One CSV row of a held-out result `r` (successes, trials, rate) with its 95% Wilson
    interval, and the row's other columns `rest`."""
    lo, hi = wilson_interval(r.successes, r.trials)
    return {"split": split, "object_type": object_type, "action": action, "sampler": sampler,
            "successes": r.successes, "trials": r.trials, "rate": f"{r.rate:.3f}",
            "low": f"{lo:.3f}", "high": f"{hi:.3f}", **rest}


def _cell(args) -> list[dict]:
    split, object_type, action, generic, kwargs = args
    return measure_cell(split, object_type, action, generic, **kwargs)


def _fmt(successes: int, trials: int) -> str:
    lo, hi = wilson_interval(successes, trials)
    return f"{successes / trials:.2f} [{lo:.2f}, {hi:.2f}]" if trials else "-"


def samplers_of(rows: Sequence[dict]) -> list[str]:
    names = list(dict.fromkeys(r["sampler"] for r in rows))
    first = [n for n in (*BASELINES, "generic") if n in names]
    return first + [n for n in names if n not in first]


def type_table(rows: Sequence[dict]) -> str:
    """Markdown: one line per (split, type, action), every sampler's rate [95% Wilson], and
    generic / learned."""
    names = samplers_of(rows)
    lines = ["| split | type | action | " + " | ".join(names) + " | generic / learned | learned: successes / attempts |",
             "|" + "---|" * (len(names) + 5)]
    for key in dict.fromkeys((r["split"], r["object_type"], r["action"]) for r in rows):
        cell = {r["sampler"]: r for r in rows if (r["split"], r["object_type"], r["action"]) == key}
        vals = [_fmt(int(cell[n]["successes"]), int(cell[n]["trials"])) if n in cell else "-"
                for n in names]
        ratio = "-"
        if "generic" in cell and "learned" in cell and int(cell["learned"]["successes"]):
            ratio = f"{_rate(cell['generic']) / _rate(cell['learned']):.2f}"
        first = next((r for r in cell.values() if r["collection_successes"] != ""),
                     next(iter(cell.values())))
        lines.append(f"| {key[0]} | {key[1]} | {key[2]} | " + " | ".join(vals) + f" | {ratio} | "
                     f"{first['collection_successes']} / {first['attempts']} |")
    return "\n".join(lines)


SUMMARY_FIELDS = ("split", "action", "sampler", "types", "successes", "trials", "rate", "low", "high",
                  "ratio_to_learned", "median_type_ratio", "types_above_careful", "types_below_careful")


def _rate(row: dict) -> float:
    return int(row["successes"]) / int(row["trials"])


def summary(rows: Sequence[dict]) -> list[dict]:
    """Per (split, action, sampler): pooled successes over the types (each type has the same
    number of trials, so this is the mean rate), its ratio to the per-type model's pooled rate,
    the median of the per-type ratios of rates (types where learned > 0; rates, so rows of
    different trial counts compare), and in how many types the sampler is above / below careful
    beyond both 95% intervals."""
    out = []
    for split, action in dict.fromkeys((r["split"], r["action"]) for r in rows):
        part = [r for r in rows if r["split"] == split and r["action"] == action]
        by = {(r["object_type"], r["sampler"]): r for r in part}
        types = list(dict.fromkeys(r["object_type"] for r in part))
        for name in samplers_of(part):
            mine = [by[(t, name)] for t in types if (t, name) in by]
            s, n = sum(int(r["successes"]) for r in mine), sum(int(r["trials"]) for r in mine)
            learned = [by[(t, "learned")] for t in types if (t, "learned") in by]
            ls, ln = sum(int(r["successes"]) for r in learned), sum(int(r["trials"]) for r in learned)
            ratios = [_rate(by[(t, name)]) / _rate(by[(t, "learned")])
                      for t in types if (t, name) in by and (t, "learned") in by
                      and int(by[(t, "learned")]["successes"]) > 0]
            above = below = 0
            for t in types:
                if (t, name) in by and (t, "careful") in by:
                    a, c = by[(t, name)], by[(t, "careful")]
                    above += float(a["low"]) > float(c["high"])
                    below += float(a["high"]) < float(c["low"])
            lo, hi = wilson_interval(s, n)
            out.append({"split": split, "action": action, "sampler": name, "types": len(mine),
                        "successes": s, "trials": n, "rate": f"{s / n:.3f}" if n else "",
                        "low": f"{lo:.3f}", "high": f"{hi:.3f}",
                        "ratio_to_learned": f"{(s / n) / (ls / ln):.3f}" if ls and n else "",
                        "median_type_ratio": f"{np.median(ratios):.3f}" if ratios else "",
                        "types_above_careful": above, "types_below_careful": below})
    return out


def summary_table(rows: Sequence[dict]) -> str:
    lines = ["| split | action | sampler | types | pooled success [95%] | / learned (pooled) | "
             "median per-type ratio | above / below careful |", "|" + "---|" * 8]
    for r in summary(rows):
        lines.append(f"| {r['split']} | {r['action']} | {r['sampler']} | {r['types']} | "
                     f"{_fmt(int(r['successes']), int(r['trials']))} | {r['ratio_to_learned'] or '-'} | "
                     f"{r['median_type_ratio'] or '-'} | {r['types_above_careful']} / "
                     f"{r['types_below_careful']} |")
    return "\n".join(lines)


def render_unseen(path: Path, indices: Sequence[int] = UNSEEN_INDICES) -> Path:
    """A PNG of the unseen objects resting in rows of ten, in their URDF orientation."""
    from afford.geometry.poses import AgentPose, Pose
    from afford.scene import ObjectSpec, SceneSpec
    from afford.sim import World
    from afford.sim.render import Camera, render_frame, save_png

    catalogue = unseen_catalogue(indices)
    names = [random_urdf_name(i) for i in indices]
    rows = -(-len(names) // 10)
    objects = tuple(
        ObjectSpec(f"o{k}", name, Pose.from_xyz_yaw((k % 10) * 0.2 - 0.9, (k // 10) * 0.22 - 0.11 * (rows - 1),
                                                     catalogue.objects[name].half_extents[2] + 0.001))
        for k, name in enumerate(names))
    spec = SceneSpec(furniture=(), objects=objects, agent=AgentPose(-2.5, -2.5, 0.0), room_size=6.0)
    with World(spec, catalogue, WorldConfig(), rng=np.random.default_rng(0)) as w:
        image = render_frame(w, width=1000, height=560,
                             camera=Camera.framing((0.0, 0.0, 0.0), 1.9, yaw_deg=0.0, pitch_deg=-50.0))
    return save_png(image, path)


def _write(path: Path, fields: Sequence[str], rows: Sequence[dict]) -> None:
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fields, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)


def run(*, out: Path, trials: int = 300, seed: int = 0, jobs: int = 2, actions: Sequence[str] = ACTIONS,
        splits: Sequence[str] = SPLITS, types: Sequence[str] | None = None,
        unseen: Sequence[int] = UNSEEN_INDICES, variants: Sequence[str] = DEFAULT_VARIANTS,
        cache: Path | None = None, baselines: bool = True, select_trials: int = 0,
        mode_trials: int = 0, batch: int = GENERIC_BATCH, budgets: Sequence[int] = (),
        drop_heights: str = DEFAULT_DROP_HEIGHTS, twin_attempts: int = 50, echo=None) -> list[dict]:
    """Measure every cell (see the module's doc) and write the CSVs in `out`; returns the rows.
    `types` restricts both splits to those names (unseen ones are random_NNN of `unseen`).
    `select_trials` > 0 adds the SELECTED model (its options chosen by leave-one-type-out on its
    own training types, that many trials per candidate and type; OUT/selection.csv); `mode_trials`
    > 0 the MODED model (its mean-shift kernel chosen so, on top of the defaults or the SELECTED
    model's options)."""
    unknown = sorted(set(variants) - set(VARIANTS))
    if unknown:
        raise ValueError(f"unknown generic variants {unknown} (choose from: {', '.join(VARIANTS)})")
    if "generic" not in variants and (baselines or budgets):
        variants = ("generic", *variants)
    catalogue = load_catalogue()
    train_types = list(catalogue.objects)
    unseen_names = [random_urdf_name(i) for i in unseen]
    wanted = set(types) if types is not None else None
    out.mkdir(parents=True, exist_ok=True)
    method = "fork" if "fork" in mp.get_all_start_methods() else "spawn"
    rows: list[dict] = []
    kwargs = dict(trials=trials, seed=seed, indices=tuple(unseen), baselines=baselines, batch=batch,
                  budgets=tuple(budgets), drop_heights=drop_heights)
    chosen: list[dict] = []

    def with_selected(models: dict, split: str, action: str, leave_out: str | None) -> dict:
        models = dict(models)
        base = None
        if select_trials > 0:
            base = models[SELECTED] = selected_model(training, action, seed=seed, pool=pool,
                                                     trials=select_trials, batch=batch, leave_out=leave_out)
            chosen.extend(selection_rows(split, leave_out or "-", base))
        if mode_trials > 0:
            if base is None:
                base = generic_models(training, action, seed=seed, variants=("generic",),
                                      leave_out=leave_out)["generic"]
            models[MODED] = selected_model(training, action, seed=seed, pool=pool, trials=mode_trials,
                                           batch=batch, leave_out=leave_out, base=base, stage="mode")
            chosen.extend(selection_rows(split, leave_out or "-", models[MODED], "mode"))
        if chosen:
            _write(out / "selection.csv", SELECTION_FIELDS, chosen)
        return models

    with ProcessPoolExecutor(max_workers=jobs, mp_context=mp.get_context(method)) as pool:
        training = training_data(train_types, actions, seed=seed, pool=pool, cache=cache,
                                 drop_heights=drop_heights)
        tasks = []
        if "unseen" in splits:
            for action in actions:
                models = with_selected(generic_models(training, action, seed=seed, variants=variants),
                                       "unseen", action, None)
                tasks += [("unseen", t, action, models, kwargs) for t in unseen_names
                          if wanted is None or t in wanted]
        if "leave-one-out" in splits:
            for held, _ in leave_one_out(train_types):
                if wanted is not None and held not in wanted:
                    continue
                for action in actions:
                    models = with_selected(generic_models(training, action, seed=seed,
                                                          variants=variants, leave_out=held),
                                           "leave-one-out", action, held)
                    tasks.append(("leave-one-out", held, action, models, kwargs))
        if "twin" in splits and "drop" in actions:
            twin_models = generic_models(training, "drop", seed=seed, variants=("generic",))
            twin_kwargs = dict(trials=trials, seed=seed, attempts=twin_attempts, batch=batch)
            indices = [i for i in unseen if wanted is None or random_urdf_name(i) in wanted]
            for result in pool.map(_twin, [(i, twin_models, twin_kwargs) for i in indices]):
                rows += result
                _write(out / "generalization.csv", FIELDS, rows)
                if echo is not None:
                    echo(type_table(result).splitlines()[-1])
        for result in pool.map(_cell, tasks):
            rows += result
            _write(out / "generalization.csv", FIELDS, rows)
            _write(out / "summary.csv", SUMMARY_FIELDS, summary(rows))
            if echo is not None:
                echo(type_table(result).splitlines()[-1])
    return rows


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, default=Path("generalization"), help="where the CSVs go")
    ap.add_argument("--trials", type=int, default=300, help="held-out trials per cell")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--actions", default=",".join(ACTIONS))
    ap.add_argument("--splits", default=",".join(SPLITS),
                    help=f"among {', '.join(SPLITS + EXTRA_SPLITS)} (twin: each unseen object and its "
                         "180-degree twin, which perception cannot tell apart; see measure_twin)")
    ap.add_argument("--twin-attempts", type=int, default=50,
                    help="attempts at each object of a twin pair for its own{k} model")
    ap.add_argument("--types", default=None,
                    help="comma-separated types to measure (random_NNN of the unseen set, catalogue "
                         "types for leave-one-out; default: all)")
    ap.add_argument("--unseen", type=int, default=len(UNSEEN_INDICES),
                    help="use the first N objects of the unseen set")
    ap.add_argument("--variants", default=",".join(DEFAULT_VARIANTS),
                    help=f"generic variants to measure besides the default ({', '.join(VARIANTS)})")
    ap.add_argument("--cache", type=Path, default=None,
                    help="keep the catalogue's training collections here between runs")
    ap.add_argument("--select-trials", type=int, default=0,
                    help=f"also measure {SELECTED}: options chosen by leave-one-type-out on the "
                         "training types, this many counted trials per candidate and type (0: off)")
    ap.add_argument("--mode-trials", type=int, default=0,
                    help=f"also measure {MODED}: the mean-shift kernel chosen by leave-one-type-out on "
                         "the training types, this many counted trials per candidate and type (0: off)")
    ap.add_argument("--budgets", default="",
                    help="comma-separated k: also measure generic-adapt{k} (the generic model adapted by "
                         "k counted trials on the object) and learned{k} (the per-type model of k attempts)")
    ap.add_argument("--drop-heights", default=DEFAULT_DROP_HEIGHTS, choices=HEIGHT_SPANS,
                    help="the drop collections' hand heights, training and per-type (chosen: as `afford "
                         "learn` ships, with its counted height probe; object: the runs before 2026-12-20)")
    ap.add_argument("--generic-batch", type=int, default=GENERIC_BATCH,
                    help="draws per generic resample call (16: the runs before 2026-12-20)")
    ap.add_argument("--generic-only", action="store_true",
                    help="measure only the generic variants (no per-type learning, hand or careful)")
    ap.add_argument("--tables", type=Path, nargs="+", default=None,
                    help="only print the tables of these generalization.csv files (runs in parts), and exit")
    ap.add_argument("--render", type=Path, default=None,
                    help="only write a PNG of the unseen set to this path, and exit")
    a = ap.parse_args(argv)
    logging.basicConfig(level=logging.ERROR)
    if a.tables is not None:
        rows = [r for path in a.tables for r in csv.DictReader(open(path, newline=""))]
        print(type_table(rows))
        print()
        print(summary_table(rows))
        return 0
    if a.render is not None:
        print(render_unseen(a.render, UNSEEN_INDICES[: a.unseen]))
        return 0
    start = time.perf_counter()
    rows = run(out=a.out, trials=a.trials, seed=a.seed, jobs=a.jobs, actions=tuple(a.actions.split(",")),
               splits=tuple(a.splits.split(",")), types=a.types.split(",") if a.types else None,
               unseen=UNSEEN_INDICES[: a.unseen], variants=tuple(a.variants.split(",")), cache=a.cache,
               baselines=not a.generic_only, select_trials=a.select_trials, mode_trials=a.mode_trials,
               batch=a.generic_batch, drop_heights=a.drop_heights,
               twin_attempts=a.twin_attempts, budgets=tuple(int(k) for k in a.budgets.split(",") if k.strip()),
               echo=lambda line: print(line, flush=True))
    print(type_table(rows))
    print()
    print(summary_table(rows))
    print(f"{len(rows)} rows in {time.perf_counter() - start:.0f} s; CSVs in {a.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
