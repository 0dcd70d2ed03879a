"""The learning curve: held-out success of the learned sampler against training attempts.

For each type and action, one collection of max(sizes) attempts is made; the model for N attempts
is fitted on its first N (the collection's draws are sequential, so this is exactly what learning
with N attempts would collect). Every point is evaluated on the same held-out trials, and the
hand-designed sampler's rate on those trials is the horizontal reference line.
"""

from __future__ import annotations

import csv
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from afford.affordances.evaluation import HeldOut, held_out_success
from afford.affordances.learning import DEFAULT_CRITERION, DEFAULT_SELECT_TRIALS, learn_model
from afford.affordances.spaces import ACTIONS
from afford.config import Catalogue, WorldConfig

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
) -> list[CurvePoint]:
    """One point per (type, action, size); `on_step` is called after each point."""
    from afford.affordances.collection import collect
    from afford.affordances.hand import HandSampler
    from afford.affordances.learned import LearnedSampler

    world = world or WorldConfig()
    hand = HandSampler(world)
    points = []
    for object_type in types:
        for action in actions:
            full = collect(catalogue, object_type, action, max(sizes), seed=seed, world=world)
            hand_rate = held_out_success(hand, catalogue, object_type, action, trials=eval_trials,
                                         seed=seed, world=world)
            for n in sorted(sizes):
                model = learn_model(catalogue, object_type, action, attempts=n, seed=seed, world=world,
                                    criterion=criterion, select_trials=select_trials,
                                    collection=full.prefix(n))
                learned = held_out_success(LearnedSampler({(object_type, action): model}, world),
                                           catalogue, object_type, action, trials=eval_trials,
                                           seed=seed, world=world)
                points.append(CurvePoint(
                    object_type, action, n, model.n_successes, model.possible,
                    model.bandwidth.multiplier if model.bandwidth is not None else None,
                    learned, hand_rate,
                ))
                if on_step is not None:
                    on_step()
    return points


CSV_FIELDS = ("object_type", "action", "attempts", "train_successes", "possible",
              "bandwidth_multiplier", "learned_success", "hand_success", "eval_trials")


def write_curve_csv(points: Sequence[CurvePoint], path: Path) -> Path:
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(CSV_FIELDS)
        for pt in points:
            w.writerow([pt.object_type, pt.action, pt.attempts, pt.successes, pt.possible,
                        "" if pt.bandwidth_multiplier is None else pt.bandwidth_multiplier,
                        f"{pt.learned.rate:.3f}", f"{pt.hand.rate:.3f}", pt.learned.trials])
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
                                     held("learned", r["learned_success"]), held("hand", r["hand_success"])))
    return points


def plot_curve(points: Sequence[CurvePoint], path: Path) -> Path:
    """One panel per object type: learned success vs attempts per action (solid), the hand
    sampler's rate (dashed, same colour)."""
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
            ax.plot([p.attempts for p in pts], [p.learned.rate for p in pts], "-", color=c,
                    label=f"{action} learned")
            ok = [p for p in pts if p.possible]
            ax.plot([p.attempts for p in ok], [p.learned.rate for p in ok], "o", color=c)
            bad = [p for p in pts if not p.possible]
            ax.plot([p.attempts for p in bad], [p.learned.rate for p in bad], "x", color=c, ms=9,
                    mew=2, label=f"{action}: < d+2 successes (impossible)" if bad else None)
            ax.axhline(pts[0].hand.rate, color=c, ls="--", lw=1.2, label=f"{action} hand")
        ax.set_title(object_type)
        ax.set_xscale("log")
        sizes = sorted({p.attempts for p in points})
        ax.set_xticks(sizes, [str(n) for n in sizes])
        ax.xaxis.set_minor_locator(NullLocator())
        ax.set_ylim(-0.03, 1.03)
        ax.grid(alpha=0.3)
    for ax in axes.flat[len(types):]:
        ax.axis("off")
    for ax in axes[-1]:
        ax.set_xlabel("training attempts")
    for ax in axes[:, 0]:
        ax.set_ylabel("held-out success")
    trials = points[0].learned.trials if points else 0
    legend: dict[str, object] = {}
    for ax in axes.flat:
        for h, label in zip(*ax.get_legend_handles_labels(), strict=True):
            legend.setdefault(label, h)
    fig.legend(list(legend.values()), list(legend), loc="lower center", ncol=min(3, len(legend)),
               frameon=False)
    fig.suptitle(f"Learned vs hand-designed samplers ({trials} held-out trials per point)")
    fig.tight_layout(rect=(0, 0.08, 1, 0.97))
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
