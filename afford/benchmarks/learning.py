"""Held-out success of the per-type samplers, and of the options for the learned one.

`python -m afford.benchmarks.learning [--types a,b] [--trials 300] [--jobs 2] [--rule R]` learns
each type's models as `afford learn` does (default budget) and measures, on the same held-out
trials (stream "evaluate", never used for fitting or selection), hand, careful, and the learned
model under each option of `--options` (default: the one learning chose; also "old", the same
model without the mean-shift stage (learning.moded) and the pickup ranking (learning.
attempt_ranked), plain KDE, densest of 8 and 32, most likely of 8 and 32 by the success
classifier of the selection trials, or of the collection's attempts: attempts8, attempts32).
`--heights` is the drop collection's hand heights, `--attempt-rank` the pickup ranking's k
(0: off). `--rule` is the drop's success
rule for collection, selection and the held-out verdict alike (afford.actions.drop.DropRule:
"on-target", the executor's, by default; "upright-on-target", the earlier passes'). Rates with 95%
Wilson intervals; a CSV (--csv) has every number.
"""

from __future__ import annotations

import argparse
import csv
import logging
import multiprocessing as mp
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path

from afford.actions.drop import HEIGHT_SPANS, DropRule
from afford.affordances.collection import PROBE_STOPS
from afford.affordances.learning import (
    ATTEMPT_RANK_ACTIONS,
    CLASSIFIER_CANDIDATES,
    DEFAULT_ATTEMPT_RANK,
    DEFAULT_ATTEMPTS,
    DEFAULT_DROP_FRAME,
    DEFAULT_DROP_HEIGHTS,
    DEFAULT_ENOUGH,
    DEFAULT_RANK,
    DEFAULT_SELECT_TRIALS,
    DROP_FRAMES,
    MODE_ACTIONS,
    MODE_CANDIDATES,
    NO_MODE,
    SHARPEN_CANDIDATES,
    SUCCESS_MULTIPLIERS,
    attempt_ranked,
    attempts_classifier,
    moded,
    sharpened,
)
from afford.affordances.spaces import ACTIONS
from afford.config import WorldConfig, load_catalogue
from afford.experiments.stats import wilson_interval

OPTIONS = ("plain", "densest8", "densest32", "classifier8", "classifier32", "attempts8",
           "attempts32", "old", "chosen", "core10", "core20")
""""chosen" is what `afford learn` ships (with the mean-shift stage, learning.moded, for drop and
the attempts' classifier ranking, learning.attempt_ranked, for pickup); "old" the same model
without either (the third pass's default, learning.NO_MODE). "attempts8" / "attempts32": the
ranking alone at k = 8 / 32."""
CORES = {"core10": 0.1, "core20": 0.2}
"""Options fitted on the dense core of the collection (fit_model's `core`), each with its own
bandwidth selection (its trials counted in its budget) and the default sharpening."""
FIELDS = ("rule", "drop_frame", "heights", "object_type", "action", "sampler", "successes", "trials", "rate", "low", "high",
          "collection_successes", "attempts", "interactions", "chosen")


def _variants(model, classifier, attempts=None) -> dict:
    out = {"plain": replace(model, sharpen=1, ranker="density", classifier=None),
           "densest8": replace(model, sharpen=8, ranker="density", classifier=None),
           "densest32": replace(model, sharpen=32, ranker="density", classifier=None)}
    if classifier is not None:
        out["classifier8"] = replace(model, sharpen=8, ranker="classifier", classifier=classifier)
        out["classifier32"] = replace(model, sharpen=32, ranker="classifier", classifier=classifier)
    if attempts is not None:  # fitted on the collection's attempts, failures included: no trial
        out["attempts8"] = replace(model, sharpen=8, ranker="classifier", classifier=attempts)
        out["attempts32"] = replace(model, sharpen=32, ranker="classifier", classifier=attempts)
    return out


def measure_type(object_type: str, *, actions=ACTIONS, trials: int = 300, seed: int = 0,
                 attempts: int = DEFAULT_ATTEMPTS, enough: int | None = DEFAULT_ENOUGH,
                 select_trials: int = DEFAULT_SELECT_TRIALS, options=OPTIONS,
                 rule: str = DropRule.ON_TARGET.value, drop_frame: str = DEFAULT_DROP_FRAME,
                 heights: str = DEFAULT_DROP_HEIGHTS,
                 attempt_rank: int = DEFAULT_ATTEMPT_RANK, probe_stop: str | None = None) -> list[dict]:
    """Rows (one per sampler) of `object_type`'s held-out success for each action, every drop
    judged by `rule` (a DropRule value), the drop collection's hand heights spanning `heights`
    (afford.actions.drop.HEIGHT_SPANS), a pickup's draws ranked by the attempts' classifier
    (learning.attempt_ranked, k = `attempt_rank`; 0: off), the "chosen" heights' probe spending
    its drops as `probe_stop` says (collection.PROBE_STOPS; None: its default)."""
    from afford.affordances.careful import CarefulSampler
    from afford.affordances.classifier import fit_classifier
    from afford.affordances.collection import collect, collection_part
    from afford.affordances.evaluation import held_out_success
    from afford.affordances.hand import HandSampler
    from afford.affordances.learned import LearnedSampler

    catalogue, world = load_catalogue(), WorldConfig()
    rows = []
    for action in actions:
        part = collection_part(action, heights, catalogue=catalogue, object_type=object_type,
                               seed=seed, world=world, rule=DropRule(rule),
                               **({} if probe_stop is None else {"probe_stop": probe_stop}))
        data = collect(catalogue, object_type, action, attempts, seed=seed, world=world, enough=enough,
                       part=part)
        model, scorer = _fit(catalogue, data, object_type, action, seed=seed, world=world, part=part,
                             select_trials=select_trials, drop_frame=drop_frame)
        samplers = {"hand": HandSampler(world), "careful": CarefulSampler(world)}
        budgets: dict[str, int] = {}
        chosen = ""
        if model.possible:
            model = model.with_budget(selection=scorer.simulated)
            classifier = fit_classifier(*scorer.labelled(), model.space.angular)
            final = sharpened(replace(model, classifier=classifier), catalogue,
                              select_trials=select_trials, seed=seed, world=world,
                              candidates=SHARPEN_CANDIDATES,
                              ranked=CLASSIFIER_CANDIDATES if DEFAULT_RANK else ())
            old = final
            on_attempts = attempts_classifier(model, data)  # fitted once: the ranking's and its own rows'
            if action in ATTEMPT_RANK_ACTIONS:
                final = attempt_ranked(final, data, attempt_rank, classifier=on_attempts)
            final = moded(final, catalogue, select_trials=select_trials, seed=seed, world=world,
                          candidates=MODE_CANDIDATES if action in MODE_ACTIONS else NO_MODE,
                          part=part)
            chosen = f"{final.ranker} {final.sharpen}" + (
                f", mode {final.mode.multiplier:g} x scott" if final.mode is not None else "")
            for name, variant in {**_variants(model, classifier, on_attempts), "old": old,
                                  "chosen": final}.items():
                if name in options:
                    samplers[name] = LearnedSampler({(object_type, action): variant}, world)
                    budgets[name] = variant.interactions
            for name, q in CORES.items():
                if name in options:
                    core = _core_model(catalogue, data, object_type, action, q, seed=seed,
                                       world=world, part=part, select_trials=select_trials,
                                       drop_frame=drop_frame)
                    samplers[name] = LearnedSampler({(object_type, action): core}, world)
                    budgets[name] = core.interactions
        else:
            final = model
        for name, sampler in samplers.items():
            r = held_out_success(sampler, catalogue, object_type, action, trials=trials, seed=seed,
                                 world=world, part=part)
            lo, hi = wilson_interval(r.successes, r.trials)
            rows.append({"rule": rule if action == "drop" else "",
                         "drop_frame": drop_frame if action == "drop" else "",
                         "heights": _heights_label(heights, data) if action == "drop" else "", "object_type": object_type, "action": action, "sampler": name,
                         "successes": r.successes, "trials": r.trials, "rate": f"{r.rate:.3f}",
                         "low": f"{lo:.3f}", "high": f"{hi:.3f}",
                         "collection_successes": int(data.success.sum()),
                         "attempts": data.attempts,
                         "interactions": budgets.get(name, final.interactions),
                         "chosen": chosen})
    return rows


def _heights_label(heights: str, data) -> str:
    """`heights`, with the hand heights the probe chose for "chosen" (the collection's proposal)."""
    return f"chosen: {data.proposal['hand_height']}" if heights == "chosen" else heights


def _fit(catalogue, data, object_type, action, *, seed, world, part, select_trials, drop_frame,
         core: float = 0.0):
    """The model `afford learn` fits on `data`'s successes (their dense core if `core` > 0),
    bandwidth chosen by success on its own validation trials, and the scorer that chose it."""
    from afford.affordances.collection import probe_budget
    from afford.affordances.evaluation import success_scorer
    from afford.affordances.model import fit_model

    scorer = success_scorer(catalogue, object_type, action, trials=select_trials, seed=seed,
                            world=world, part=part)
    model = fit_model(object_type, action, data.successes(), data.attempts, seed=seed,
                      catalogue=catalogue, world=world, proposal=data.proposal, scorer=scorer,
                      multipliers=SUCCESS_MULTIPLIERS,
                      rule=part.success_rule if part is not None else None,
                      held_offset=data.held_offset if drop_frame == "object" else None,
                      core=core).with_budget(**probe_budget(data))
    return model, scorer


def _core_model(catalogue, data, object_type, action, core, *, seed, world, part, select_trials,
                drop_frame):
    """The learned model as `afford learn` fits it, on the dense core of `data`'s successes."""
    model, scorer = _fit(catalogue, data, object_type, action, seed=seed, world=world, part=part,
                         select_trials=select_trials, drop_frame=drop_frame, core=core)
    if not model.possible:
        return model
    model = model.with_budget(selection=scorer.simulated)
    return sharpened(model, catalogue, select_trials=select_trials, seed=seed, world=world,
                     candidates=SHARPEN_CANDIDATES)


def _measure(args) -> list[dict]:
    measure, object_type, kwargs = args
    return measure(object_type, **kwargs)


def run_per_type(measure, types, kwargs: dict, *, jobs: int, csv_path: Path | None, fields,
                 table) -> list[dict]:
    """`measure(type, **kwargs)`'s rows for every type, in `jobs` processes, in the order of
    `types`; the CSV (if any) rewritten and `table(rows)`'s last line printed as each type
    finishes, the whole table at the end."""
    start = time.perf_counter()
    method = "fork" if "fork" in mp.get_all_start_methods() else "spawn"
    rows: list[dict] = []
    with ProcessPoolExecutor(max_workers=jobs, mp_context=mp.get_context(method)) as pool:
        for result in pool.map(_measure, [(measure, t, kwargs) for t in types]):
            rows += result
            if csv_path is not None:
                with open(csv_path, "w", newline="") as fh:
                    w = csv.DictWriter(fh, fields, lineterminator="\n")
                    w.writeheader()
                    w.writerows(rows)
            print(table(result).splitlines()[-1], flush=True)
    print(table(rows))
    print(f"{len(types)} types in {time.perf_counter() - start:.0f} s", file=sys.stderr)
    return rows


def markdown(rows: list[dict]) -> str:
    """One line per (type, action): every sampler's rate [95% Wilson]."""
    present = {r["sampler"] for r in rows}
    names = tuple(n for n in ("hand", "careful", *OPTIONS) if n in present)
    lines = ["| type | action | " + " | ".join(names) + " | choice | successes / attempts | budget |",
             "|" + "---|" * (len(names) + 5)]
    keys = list(dict.fromkeys((r["object_type"], r["action"]) for r in rows))
    for key in keys:
        cell = {r["sampler"]: r for r in rows if (r["object_type"], r["action"]) == key}
        first = next(iter(cell.values()))
        vals = [f"{float(cell[n]['rate']):.2f} [{float(cell[n]['low']):.2f}, {float(cell[n]['high']):.2f}]"
                if n in cell else "-" for n in names]
        lines.append(f"| {key[0]} | {key[1]} | " + " | ".join(vals)
                     + f" | {first['chosen'] or 'impossible'} | {first['collection_successes']} / "
                       f"{first['attempts']} | {first['interactions']} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--types", default=None, help="comma-separated types (default: the catalogue's)")
    ap.add_argument("--actions", default=",".join(ACTIONS))
    ap.add_argument("--trials", type=int, default=300)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--csv", type=Path, default=None)
    ap.add_argument("--options", default="chosen",
                    help=f"learned variants to measure (of {','.join(OPTIONS)})")
    ap.add_argument("--drop-frame", default=DEFAULT_DROP_FRAME, choices=list(DROP_FRAMES),
                    help="the drop KDE's features: the hand point, or the held object (perceived)")
    ap.add_argument("--rule", default=DropRule.ON_TARGET.value, choices=[r.value for r in DropRule],
                    help="the drop's success rule (collection, selection and held-out verdict)")
    ap.add_argument("--heights", default=DEFAULT_DROP_HEIGHTS, choices=list(HEIGHT_SPANS),
                    help="the drop collection's hand heights: up to DROP_SPAN above the object's "
                         "height (the old), above the lowest release, or 'chosen': a band picked per "
                         "type by a counted height probe")
    ap.add_argument("--attempt-rank", type=int, default=DEFAULT_ATTEMPT_RANK,
                    help="pickup: the most likely of K draws by the attempts' classifier (0: off)")
    ap.add_argument("--probe-stop", default=None, choices=list(PROBE_STOPS),
                    help="the height probe: stop a band once it cannot win (sequential, the default) "
                         "or drop every band to its end (exhaustive, the sixth pass's); the same band either way")
    a = ap.parse_args(argv)
    logging.basicConfig(level=logging.ERROR)
    types = a.types.split(",") if a.types else list(load_catalogue().objects)
    kwargs = dict(actions=tuple(a.actions.split(",")), trials=a.trials, seed=a.seed,
                  options=tuple(a.options.split(",")), rule=a.rule,
                  drop_frame=a.drop_frame, heights=a.heights,
                  attempt_rank=a.attempt_rank, probe_stop=a.probe_stop)
    run_per_type(measure_type, types, kwargs, jobs=a.jobs, csv_path=a.csv, fields=FIELDS,
                 table=markdown)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
