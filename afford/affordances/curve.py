"""The learning curve: held-out success of the learned sampler against training attempts.

For each type and action, one collection of max(sizes) attempts is made; the model for N attempts
is fitted on its first N (the collection's draws are sequential, so this is exactly what learning
with N attempts would collect). Every point is evaluated on the same held-out trials, and the
hand-designed and careful samplers' rates on those trials are the horizontal reference lines, and
so is the generic model's when one is given for the type (trained on other types: it spends none
of this type's interactions).
"""

from __future__ import annotations

import csv
import logging
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from afford.actions import subjects
from afford.affordances.evaluation import HeldOut, held_out_success
from afford.affordances.kde import KDEError
from afford.affordances.learning import (
    DEFAULT_CRITERION,
    DEFAULT_DROP_HEIGHTS,
    DEFAULT_SELECT_TRIALS,
    learn_model,
)
from afford.affordances.spaces import ACTIONS
from afford.config import Catalogue, WorldConfig

log = logging.getLogger(__name__)

DEFAULT_SIZES = (25, 50, 100, 200, 400, 800)


@dataclass(frozen=True)
class CurvePoint:
    object_type: str
    action: str
    attempts: int
    successes: int  # training successes among the first `attempts`
    possible: bool
    bandwidth_multiplier: float | None
    learned: HeldOut
    hand: HeldOut
    interactions: int = 0  # the model's interaction budget (collection + selection trials)
    careful: HeldOut | None = None  # the careful sampler on the same trials (None: not measured)
    generic: HeldOut | None = None  # the generic model (trained on other types) on the same trials


def learning_curve(
    catalogue: Catalogue,
    types: Iterable[str],
    *,
    actions: Sequence[str] = ACTIONS,
    sizes: Sequence[int] = DEFAULT_SIZES,
    seed: int = 0,
    eval_trials: int = 200,
    world: WorldConfig | None = None,
    criterion: str = DEFAULT_CRITERION,
    select_trials: int = DEFAULT_SELECT_TRIALS,
    on_step: Callable[[], None] | None = None,
    generic: Mapping[tuple[str, str], object] | None = None,
    drop_heights: str = DEFAULT_DROP_HEIGHTS,
    jobs: int = 1,
) -> list[CurvePoint]:
    """One point per (type, action, size); `on_step` is called after each point. `generic`
    ((type, action) -> GenericModel, e.g. fitted on the other types) adds its flat line. The drop
    collection's hand heights span `drop_heights` (learning.DEFAULT_DROP_HEIGHTS, as `afford learn`).
    `jobs` > 1 runs the types in that many processes (each type draws from its own streams, so the
    points are the same; `on_step` is then called as each type's points arrive, once a point)."""
    types = list(types)
    kwargs = dict(catalogue=catalogue, actions=actions, sizes=sizes, seed=seed, eval_trials=eval_trials, world=world,
                  criterion=criterion, select_trials=select_trials, generic=generic,
                  drop_heights=drop_heights)
    if jobs > 1 and len(types) > 1:
        import multiprocessing as mp
        from concurrent.futures import ProcessPoolExecutor

        method = "fork" if "fork" in mp.get_all_start_methods() else "spawn"
        points = []
        with ProcessPoolExecutor(max_workers=jobs, mp_context=mp.get_context(method)) as pool:
            for part in pool.map(_type_curve, [(t, kwargs) for t in types]):
                points += part
                for _ in part if on_step is not None else ():
                    on_step()
        return points
    return [p for t in types for p in _curve_of_type(t, on_step=on_step, **kwargs)]


def _type_curve(args) -> list[CurvePoint]:
    object_type, kwargs = args
    return _curve_of_type(object_type, **kwargs)


def _curve_of_type(object_type, *, catalogue, actions, sizes, seed, eval_trials, world, criterion,
                   select_trials, generic, drop_heights, on_step=None) -> list[CurvePoint]:
    from afford.affordances.careful import CarefulSampler
    from afford.affordances.collection import collect, collection_part
    from afford.affordances.hand import HandSampler
    from afford.affordances.learned import GenericSampler, LearnedSampler

    world = world or WorldConfig()
    hand, careful = HandSampler(world), CarefulSampler(world)
    points = []
    for action in actions:
        if object_type not in subjects(catalogue, action):  # open/close: cabinet types only
            continue
        full = collect(catalogue, object_type, action, max(sizes), seed=seed, world=world,
                       part=collection_part(action, drop_heights, catalogue=catalogue,
                                            object_type=object_type, seed=seed, world=world))
        hand_rate = held_out_success(hand, catalogue, object_type, action, trials=eval_trials,
                                     seed=seed, world=world)
        careful_rate = held_out_success(careful, catalogue, object_type, action,
                                        trials=eval_trials, seed=seed, world=world)
        model_g = (generic or {}).get((object_type, action))
        generic_rate = None if model_g is None else held_out_success(
            GenericSampler({}, world, generic={action: model_g}), catalogue, object_type, action,
            trials=eval_trials, seed=seed, world=world)
        for n in sorted(sizes):
            try:
                model = learn_model(catalogue, object_type, action, attempts=n, seed=seed,
                                    world=world, criterion=criterion, select_trials=select_trials,
                                    collection=full.prefix(n))
            except KDEError as exc:  # e.g. a drop's dz with no spread at all: no point, said so
                log.warning("learning curve: %s %s at %d attempts: no model (%s)", object_type,
                            action, n, exc)
                continue
            learned = held_out_success(LearnedSampler({(object_type, action): model}, world),
                                       catalogue, object_type, action, trials=eval_trials,
                                       seed=seed, world=world)
            points.append(CurvePoint(
                object_type, action, n, model.n_successes, model.possible,
                model.bandwidth.multiplier if model.bandwidth is not None else None,
                learned, hand_rate, model.interactions, careful_rate, generic_rate,
            ))
            if on_step is not None:
                on_step()
    return points


CSV_FIELDS = ("object_type", "action", "attempts", "train_successes", "possible",
              "bandwidth_multiplier", "learned_success", "hand_success", "eval_trials",
              "interactions", "careful_success", "generic_success")


def write_curve_csv(points: Sequence[CurvePoint], path: Path) -> Path:
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(CSV_FIELDS)
        for pt in points:
            w.writerow([pt.object_type, pt.action, pt.attempts, pt.successes, pt.possible,
                        "" if pt.bandwidth_multiplier is None else pt.bandwidth_multiplier,
                        f"{pt.learned.rate:.3f}", f"{pt.hand.rate:.3f}", pt.learned.trials,
                        pt.interactions,
                        "" if pt.careful is None else f"{pt.careful.rate:.3f}",
                        "" if pt.generic is None else f"{pt.generic.rate:.3f}"])
    return path


def read_curve_csv(path: Path) -> list[CurvePoint]:
    """The points of a curve CSV written by :func:`write_curve_csv` (to re-plot it)."""
    points = []
    with open(path, newline="") as fh:
        for r in csv.DictReader(fh):
            n = int(r["eval_trials"])
            mult = float(r["bandwidth_multiplier"]) if r["bandwidth_multiplier"] else None

            def held(name: str, rate: str, r=r, n=n) -> HeldOut:
                return HeldOut(name, r["object_type"], r["action"], round(float(rate) * n), n)

            points.append(CurvePoint(r["object_type"], r["action"], int(r["attempts"]),
                                     int(r["train_successes"]), r["possible"] == "True", mult,
                                     held("learned", r["learned_success"]), held("hand", r["hand_success"]),
                                     int(r.get("interactions") or r["attempts"]),
                                     held("careful", r["careful_success"])
                                     if r.get("careful_success") else None,
                                     held("learned-generic", r["generic_success"])
                                     if r.get("generic_success") else None))
    return points


def _budget(p: CurvePoint) -> int:
    return p.interactions or p.attempts


def _wilson(h: HeldOut) -> tuple[float, float]:
    """95% Wilson interval of a held-out rate."""
    n = h.trials
    if n == 0:
        return 0.0, 1.0
    z, r = 1.959963984540054, h.successes / n
    centre = (r + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(r * (1 - r) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def _tick_labels(sizes: Sequence[int], gap: float = 0.07) -> list[str]:
    """Each budget's label, blank where it would overlap the last one shown (closer than `gap`
    on the log10 axis); the CSV has every number."""
    labels, last = [], None
    for n in sizes:
        show = last is None or math.log10(n) - math.log10(last) >= gap
        labels.append(str(n) if show else "")
        last = n if show else last
    return labels


def plot_curve(points: Sequence[CurvePoint], path: Path) -> Path:
    """One panel per object type: learned success vs the interaction budget per action (solid,
    with its 95% Wilson band), the hand sampler's rate (dashed, same colour, its band dotted) and
    the careful sampler's (dash-dot, its band shaded) and the generic model's, if measured (dotted,
    its band sparsely dotted): none of them learns from this type, so all three are flat."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import NullLocator

    types = list(dict.fromkeys(p.object_type for p in points))
    actions = list(dict.fromkeys(p.action for p in points))
    cols = min(3, len(types))
    rows = -(-len(types) // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.2 * rows), squeeze=False,
                             sharex=True, sharey=True)
    colours = {"pickup": "tab:blue", "drop": "tab:red"}
    for ax, object_type in zip(axes.flat, types, strict=False):
        for action in actions:
            pts = [p for p in points if p.object_type == object_type and p.action == action]
            if not pts:
                continue
            c = colours.get(action, "tab:gray")
            xs = [_budget(p) for p in pts]
            ax.plot(xs, [p.learned.rate for p in pts], "-", color=c, label=f"{action} learned")
            bands = [_wilson(p.learned) for p in pts]
            ax.fill_between(xs, [b[0] for b in bands], [b[1] for b in bands], color=c, alpha=0.15,
                            lw=0)
            ok = [p for p in pts if p.possible]
            ax.plot([_budget(p) for p in ok], [p.learned.rate for p in ok], "o", color=c)
            bad = [p for p in pts if not p.possible]
            ax.plot([_budget(p) for p in bad], [p.learned.rate for p in bad], "x", color=c, ms=9,
                    mew=2, label=f"{action}: < d+2 successes (impossible)" if bad else None)
            ax.axhline(pts[0].hand.rate, color=c, ls="--", lw=1.2, label=f"{action} hand")
            lo, hi = _wilson(pts[0].hand)
            ax.axhline(lo, color=c, ls=":", lw=0.8)
            ax.axhline(hi, color=c, ls=":", lw=0.8)
            if pts[0].careful is not None:
                ax.axhline(pts[0].careful.rate, color=c, ls="-.", lw=1.6, alpha=0.7,
                           label=f"{action} careful")
                lo, hi = _wilson(pts[0].careful)
                ax.axhspan(lo, hi, color=c, alpha=0.07, lw=0)
            if pts[0].generic is not None:
                ax.axhline(pts[0].generic.rate, color=c, ls=(0, (1, 1)), lw=2.0,
                           label=f"{action} generic (other types)")
                lo, hi = _wilson(pts[0].generic)
                for edge in (lo, hi):
                    ax.axhline(edge, color=c, ls=(0, (1, 3)), lw=0.7)
        ax.set_title(object_type)
        ax.set_xscale("log")
        sizes = sorted({_budget(p) for p in points})
        ax.set_xticks(sizes, _tick_labels(sizes), rotation=45)
        ax.xaxis.set_minor_locator(NullLocator())
        ax.set_ylim(-0.03, 1.03)
        ax.grid(alpha=0.3)
    for ax in axes.flat[len(types):]:
        ax.axis("off")
    for ax in axes[-1]:
        ax.set_xlabel("interaction budget (simulated trials)")
    for ax in axes[:, 0]:
        ax.set_ylabel("held-out success")
    trials = points[0].learned.trials if points else 0
    legend: dict[str, object] = {}
    for ax in axes.flat:
        for h, label in zip(*ax.get_legend_handles_labels(), strict=True):
            legend.setdefault(label, h)
    fig.legend(list(legend.values()), list(legend), loc="lower center", ncol=min(3, len(legend)),
               frameon=False)
    others = ", and the generic model trained on the other types" if any(p.generic is not None for p in points) else ""
    fig.suptitle(f"Learned vs hand-designed and careful samplers{others} ({trials} held-out trials per point)")
    fig.tight_layout(rect=(0, 0.06 + 0.1 / rows, 1, 0.97))
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
