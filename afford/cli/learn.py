"""`afford learn`: collect interaction data, fit the KDE affordance models, save, evaluate."""

from __future__ import annotations

import csv
import os
import time
from pathlib import Path

import typer
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn
from rich.table import Table

from afford.actions import subjects
from afford.affordances.learning import DEFAULT_DROP_HEIGHTS
from afford.affordances.models import (
    ACTIONS,
    CRITERIA,
    DEFAULT_ATTEMPTS,
    DEFAULT_CRITERION,
    DEFAULT_ENOUGH,
    DEFAULT_SELECT_TRIALS,
)
from afford.cli.app import app
from afford.cli.output import console, err_console, fail
from afford.config import ConfigError

DEFAULT_JOBS = min(2, os.cpu_count() or 1)

SUMMARY_FIELDS = (
    "object_type", "action", "attempts", "successes", "proposal_success", "status",
    "bandwidth_criterion", "bandwidth_multiplier", "bandwidth_factor", "scott_factor",
    "criterion_score", "criterion_score_scott", "refinement", "sharpen", "collection_trials",
    "selection_trials", "interactions", "learned_success", "hand_success", "generic_success",
    "eval_trials",
)


def _sizes(text: str) -> tuple[int, ...]:
    try:
        sizes = tuple(sorted({int(s) for s in text.split(",") if s.strip()}))
    except ValueError:
        raise fail(f"--curve-sizes must be comma-separated integers, not {text!r}") from None
    if not sizes or sizes[0] <= 0:
        raise fail("--curve-sizes must be positive integers")
    return sizes


@app.command()
def learn(
    catalogue: Path | None = typer.Option(None, "--catalogue", help="Object catalogue YAML (default: afford/configs/objects.yaml)."),
    objects: str | None = typer.Option(None, "--objects", help="Comma-separated object or cabinet types (default: all in the catalogue; cabinets learn open/close)."),
    attempts: int = typer.Option(DEFAULT_ATTEMPTS, "--attempts", "-n", help="Random attempts per (type, action)."),
    out: Path | None = typer.Option(None, "--out", "-o", help="Models directory (default: $AFFORD_MODELS or models/)."),
    seed: int = typer.Option(0, "--seed", "-s", help="Seed of the collection, the selection and the evaluation."),
    eval_trials: int = typer.Option(200, "--eval-trials", help="Held-out trials per sampler, type and action (0: skip)."),
    bandwidth: str = typer.Option(DEFAULT_CRITERION, "--bandwidth", help="Bandwidth criterion: success (simulated validation trials) or loglik (k-fold held-out log-likelihood)."),
    select_trials: int = typer.Option(DEFAULT_SELECT_TRIALS, "--select-trials", help="Validation trials per bandwidth candidate (--bandwidth success)."),
    curve: bool = typer.Option(False, "--curve", help="Also write OUT/learning_curve.png and .csv: held-out success against training attempts."),
    curve_sizes: str = typer.Option("25,50,100,200,400,800", "--curve-sizes", help="Training attempts of the learning curve's points."),
    enough: int = typer.Option(DEFAULT_ENOUGH, "--enough", help="Stop a (type, action)'s collection once this many attempts succeeded (0: make all --attempts)."),
    jobs: int = typer.Option(DEFAULT_JOBS, "--jobs", "-j", help="Worker processes, one object type each (the models are the same bytes for any number)."),
    heights: str = typer.Option(DEFAULT_DROP_HEIGHTS, "--heights", help="The drop collection's hand heights: chosen (a band per type, by a counted height probe), object (one span from the object's height: 0.75 m in the default world) or lowest (up to DROP_SPAN above the lowest release)."),
    generic: bool = typer.Option(False, "--generic", help="Also fit one generic model per action over all the types (OUT/generic/), conditioned on perceived features; `--method learned-generic` uses it."),
    generic_select_trials: int = typer.Option(0, "--generic-select-trials", help="With --generic: choose the generic drop model's options and mean-shift kernel by leave-one-type-out validation, this many counted trials per candidate and type (0: the defaults, no trial)."),
    generic_select: str = typer.Option("selection,mode", "--generic-select", help="Which selection stages --generic-select-trials runs (selection: feature bandwidth, concentration, low release, 12 candidates; mode: the mean shift's kernel, 3)."),
) -> None:
    """Learn the affordance models: try each action on each object type alone in an empty room,
    fit one KDE per (type, action) on the successes, save them, and report held-out success of the
    learned and hand-designed samplers. Exit code 2 for bad input."""
    from afford.affordances.models import default_models_dir

    if attempts <= 0:
        raise fail(f"--attempts must be positive, not {attempts}")
    if eval_trials < 0:
        raise fail(f"--eval-trials must be 0 or more, not {eval_trials}")
    if bandwidth not in CRITERIA:
        raise fail(f"--bandwidth must be one of {', '.join(CRITERIA)}, not {bandwidth!r}")
    if select_trials <= 0:
        raise fail(f"--select-trials must be positive, not {select_trials}")
    if enough < 0:
        raise fail(f"--enough must be 0 or more, not {enough}")
    if jobs <= 0:
        raise fail(f"--jobs must be positive, not {jobs}")
    from afford.actions.drop import HEIGHT_SPANS

    if heights not in HEIGHT_SPANS:
        raise fail(f"--heights must be one of {', '.join(HEIGHT_SPANS)}, not {heights!r}")
    if generic_select_trials < 0:
        raise fail(f"--generic-select-trials must be 0 or more, not {generic_select_trials}")
    stages = tuple(s.strip() for s in generic_select.split(",") if s.strip())
    from afford.affordances.generic_selection import STAGE_CANDIDATES

    if not stages or set(stages) - set(STAGE_CANDIDATES):
        raise fail(f"--generic-select must name stages among {', '.join(STAGE_CANDIDATES)}, not {generic_select!r}")
    sizes = _sizes(curve_sizes) if curve else ()
    try:
        from afford.config import load_catalogue

        cat = load_catalogue(catalogue)
    except ConfigError as exc:
        raise fail(str(exc)) from None
    types = [*cat.objects, *cat.cabinets]
    if objects is not None:
        types = [t.strip() for t in objects.split(",") if t.strip()]
        unknown = [t for t in types if t not in cat.objects and t not in cat.cabinets]
        if unknown or not types:
            raise fail(
                f"unknown object type(s) {', '.join(unknown) or '(none given)'} "
                f"(catalogue has: {', '.join([*cat.objects, *cat.cabinets])})"
            )
        types = list(dict.fromkeys(types))
    out = out or default_models_dir()
    if out.exists() and not out.is_dir():
        raise fail(f"--out {out} exists and is not a directory")
    try:
        _run(cat, types, attempts, out, seed, eval_trials, bandwidth, select_trials, sizes, generic,
             enough=enough or None, jobs=jobs,
             generic_select=(generic_select_trials, stages) if generic_select_trials else None,
             drop_heights=heights)
    except ConfigError as exc:
        raise fail(str(exc)) from None


def _run(cat, types, attempts, out, seed, eval_trials, criterion, select_trials, sizes,
         generic=False, *, enough=DEFAULT_ENOUGH, jobs=1, generic_select=None,
         drop_heights=DEFAULT_DROP_HEIGHTS) -> None:
    from afford.affordances.learning import learn_generic, learn_models

    start = time.perf_counter()
    rows = []
    collections: dict = {}
    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())
    with Progress(*columns, console=err_console, transient=False) as progress:
        pairs = sum(t in subjects(cat, a) for t in types for a in ACTIONS)  # open/close: cabinets only
        bar = progress.add_task("learning", total=pairs)

        def on_stage(object_type: str, action: str, stage: str) -> None:
            progress.update(bar, description=f"{object_type} {action}: {stage}")

        def on_model(model) -> None:
            progress.advance(bar)
            if eval_trials:
                on_stage(model.object_type, model.action, "evaluating")
            rows.append(_evaluated(cat, model, eval_trials, seed))

        learn_models(cat, out, types=types, attempts=attempts, seed=seed, criterion=criterion,
                     select_trials=select_trials, enough=enough, jobs=jobs, on_stage=on_stage,
                     on_model=on_model, collections=collections, drop_heights=drop_heights)
        if generic:
            progress.update(bar, description="generic models: fitting")
            fitted = learn_generic(cat, out, types=types, attempts=attempts, seed=seed,
                                   collections=collections)
            if generic_select is not None:
                progress.update(bar, description="generic models: selecting (counted trials)")
                fitted = _select_generic(cat, fitted, collections, out, seed, jobs, *generic_select)
            if eval_trials:
                _evaluate_generic(cat, fitted, rows, eval_trials, seed)
    elapsed = time.perf_counter() - start
    summary = out / "summary.csv"
    with open(summary, "w", newline="") as fh:
        w = csv.DictWriter(fh, SUMMARY_FIELDS, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    console.print(_table(rows, attempts, eval_trials))
    console.print(f"models and summary.csv written to {out} in {elapsed:.1f} s "
                  f"(seed {seed}, bandwidth by {criterion})", highlight=False)
    if sizes:
        loo = _leave_one_out_generic(cat, types, collections, attempts, seed) if generic else None
        _curve(cat, types, sizes, out, seed, eval_trials or 200, criterion, select_trials, loo, jobs=jobs,
               drop_heights=drop_heights)


def _select_generic(cat, fitted: dict, collections: dict, out, seed: int, jobs: int, trials: int,
                    stages: tuple[str, ...]) -> dict:
    """The generic models with SELECT_ACTIONS' options chosen by counted leave-one-type-out
    trials (afford.affordances.generic_selection), saved over the defaults' files."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    from afford.affordances.generic import perceived_features, save_generic
    from afford.affordances.generic_selection import SELECT_ACTIONS, select_generic
    from afford.affordances.learning import perceived_type
    from afford.config import WorldConfig

    world = WorldConfig()
    chosen = dict(fitted)
    method = "fork" if "fork" in mp.get_all_start_methods() else "spawn"
    with ProcessPoolExecutor(max_workers=jobs, mp_context=mp.get_context(method)) as pool:
        for action, model in fitted.items():
            if action not in SELECT_ACTIONS:
                continue
            types = [t for (t, a) in collections if a == action and t in cat.objects]
            per_type = {t: (perceived_features(perceived_type(cat, t, world)), collections[(t, action)].successes())
                        for t in types}
            chosen[action] = select_generic(action, per_type, seed=seed, trials=trials, budget=model.budget,
                                            stages=stages, mapper=pool.map if jobs > 1 else map,
                                            catalogue=cat)
            save_generic(chosen[action], out)
    return chosen


def _evaluate_generic(cat, models, rows, eval_trials: int, seed: int) -> None:
    """Held-out success of the generic models on each row's type (seen in training)."""
    from afford.affordances.evaluation import held_out_success
    from afford.affordances.learned import GenericSampler
    from afford.config import WorldConfig

    world = WorldConfig()
    sampler = GenericSampler({}, world, generic=models)
    for r in rows:
        if r["action"] in models:
            rate = held_out_success(sampler, cat, r["object_type"], r["action"], trials=eval_trials,
                                    seed=seed, world=world).rate
            r["generic_success"] = f"{rate:.3f}"


def _evaluated(cat, model, eval_trials: int, seed: int) -> dict:
    """The summary row of `model`, with held-out success of it and of the hand design."""
    from afford.affordances.evaluation import held_out_success
    from afford.affordances.hand import HandSampler
    from afford.affordances.learned import LearnedSampler
    from afford.config import WorldConfig

    learned = hand = None
    if eval_trials:
        world = WorldConfig()
        sampler = LearnedSampler({(model.object_type, model.action): model}, world)
        kwargs = dict(trials=eval_trials, seed=seed, world=world)
        learned = held_out_success(sampler, cat, model.object_type, model.action, **kwargs)
        hand = held_out_success(HandSampler(world), cat, model.object_type, model.action, **kwargs)
    return _row(model, learned, hand, eval_trials)


def _fmt(x, spec=".2f") -> str:
    return "" if x is None else format(x, spec)


def _num(text: str) -> float | None:
    return float(text) if text not in ("", None) else None


def _row(model, learned, hand, trials) -> dict:
    bw = model.bandwidth
    return {
        "object_type": model.object_type,
        "action": model.action,
        "attempts": model.attempts,
        "successes": model.n_successes,
        "proposal_success": f"{model.success_rate:.3f}",
        "status": model.status.value,
        "bandwidth_criterion": bw.criterion if bw else "",
        "bandwidth_multiplier": _fmt(bw.multiplier if bw else None, "g"),
        "bandwidth_factor": _fmt(bw.factor if bw else None, ".4f"),
        "scott_factor": _fmt(bw.scott_factor if bw else None, ".4f"),
        "criterion_score": _fmt(max(bw.scores) if bw and bw.scores else None, ".4f"),
        "criterion_score_scott": _fmt(bw.scott_score if bw else None, ".4f"),
        "refinement": model.refinement,
        "sharpen": model.sharpen,
        "collection_trials": model.budget.get("collection", model.attempts),
        "selection_trials": model.budget.get("selection", 0),
        "interactions": model.interactions,
        "learned_success": _fmt(learned.rate if learned else None, ".3f"),
        "hand_success": _fmt(hand.rate if hand else None, ".3f"),
        "generic_success": "",
        "eval_trials": trials,
    }


def _table(rows, attempts, trials) -> Table:
    t = Table(
        title=f"Affordance models: {attempts} attempts each, held-out success over {trials} trials",
        caption="random: success rate of the random proposal; bw/Scott: chosen bandwidth over "
        "Scott's; score: the criterion's score of the chosen bandwidth and of Scott's; trials: "
        "the interaction budget (every simulated trial spent learning the model)",
    )
    cols = ["type", "action", "random", "bw/Scott", "score", "Scott's", "trials", "learned", "hand"]
    if any(r.get("generic_success") for r in rows):
        cols.append("generic")
    for col in cols:
        t.add_column(col, justify="left" if col in ("type", "action") else "right")
    for r in rows:
        impossible = r["status"] == "impossible"
        t.add_row(
            r["object_type"], r["action"],
            f"{float(r['proposal_success']):.2f}",
            "impossible" if impossible else r["bandwidth_multiplier"],
            _fmt(_num(r["criterion_score"])), _fmt(_num(r["criterion_score_scott"])),
            str(r["interactions"]), _fmt(_num(r["learned_success"])), _fmt(_num(r["hand_success"])),
            *([_fmt(_num(r["generic_success"]))] if "generic" in cols else []),
        )
    return t


def _leave_one_out_generic(cat, types, collections, attempts, seed) -> dict:
    """(type, action) -> the generic model fitted on the other learned object types (the curve's
    generic line: a model that never saw the type)."""
    from afford.affordances.generic import leave_one_out
    from afford.affordances.learning import learn_generic

    objects = [t for t in types if t in cat.objects]
    if len(objects) < 2:
        return {}
    return {(held, action): model for held, others in leave_one_out(objects)
            for action, model in learn_generic(cat, None, types=others, attempts=attempts, seed=seed,
                                               collections=collections).items()}


def _curve(cat, types, sizes, out, seed, trials, criterion, select_trials, generic=None, jobs=1,
           drop_heights=DEFAULT_DROP_HEIGHTS) -> None:
    from afford.affordances.curve import learning_curve, plot_curve, write_curve_csv

    start = time.perf_counter()
    columns = (TextColumn("learning curve"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())
    with Progress(*columns, console=err_console) as progress:
        pairs = sum(t in subjects(cat, a) for t in types for a in ACTIONS)
        task = progress.add_task("curve", total=pairs * len(sizes))
        points = learning_curve(cat, types, sizes=sizes, seed=seed, eval_trials=trials,
                                criterion=criterion, select_trials=select_trials,
                                on_step=lambda: progress.advance(task), generic=generic, jobs=jobs,
                                drop_heights=drop_heights)
    csv_path = write_curve_csv(points, out / "learning_curve.csv")
    png = plot_curve(points, out / "learning_curve.png")
    console.print(f"learning curve written to {png} and {csv_path.name} "
                  f"in {time.perf_counter() - start:.1f} s", highlight=False)
