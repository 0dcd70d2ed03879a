"""Plots of a sweep (matplotlib, Agg backend; written atomically like the tables)."""

from __future__ import annotations

import io
from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from afford.experiments.store import atomic_write_bytes  # noqa: E402

COLORS = {"hand": "#4C72B0", "careful": "#55A868", "learned": "#DD8452", "learned-generic": "#8172B3"}
FALLBACK = ["#C44E52", "#8172B3", "#937860", "#64B5CD"]


def _color(method: str, i: int) -> str:
    return COLORS.get(method, FALLBACK[i % len(FALLBACK)])


def _groups(frame: pd.DataFrame) -> list[tuple[int, int]]:
    return sorted(
        {(int(t), int(d)) for t, d in zip(frame["task"], frame["distractors"], strict=True)}
    )


def _save(fig: plt.Figure, path: Path) -> Path:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=120, bbox_inches="tight")
    plt.close(fig)
    return atomic_write_bytes(path, buffer.getvalue())


def _grouped_axes(frame: pd.DataFrame, methods: Sequence[str]):
    """One x position per (task, distractors) group, and the width of each method's slot."""
    groups = _groups(frame) if not frame.empty else []
    fig, ax = plt.subplots(figsize=(max(5.0, 1.3 * len(groups) + 2), 4.0))
    return groups, fig, ax, 0.8 / max(1, len(methods)), np.arange(len(groups))


def plot_success(
    table: pd.DataFrame, path: Path | str, *, methods: Sequence[str], title: str
) -> Path:
    """Grouped bars: one group per (task, distractors), one bar per method, Wilson error bars."""
    groups, fig, ax, width, x = _grouped_axes(table, methods)
    cells = {(r.task, r.distractors, r.method): r for r in table.itertuples()}
    for i, method in enumerate(methods):
        rows = [cells.get((t, d, method)) for t, d in groups]
        rate = np.array([r.rate if r else np.nan for r in rows])
        low = np.array([r.rate - r.ci_low if r else 0 for r in rows])
        high = np.array([r.ci_high - r.rate if r else 0 for r in rows])
        xs = x - 0.4 + width * (i + 0.5)
        ax.bar(xs, 100 * rate, width * 0.92, label=method, color=_color(method, i))
        ax.errorbar(
            xs, 100 * rate, yerr=100 * np.vstack([low, high]), fmt="none", ecolor="black",
            elinewidth=1, capsize=3,
        )  # fmt: skip
    labels = []
    for t, d in groups:
        ns = [cells[(t, d, m)].n for m in methods if (t, d, m) in cells]
        n = f"n={ns[0]}" if len(set(ns)) == 1 else "n=" + "/".join(map(str, ns))
        labels.append(f"Task {t}\n{d} extra\n{n}")
    ax.set_xticks(x, labels)
    ax.set_ylim(0, 119)
    ax.set_yticks(range(0, 101, 20))
    ax.set_ylabel("success rate (%)")
    ax.set_title(f"{title}: success with 95% Wilson intervals")
    ax.legend(loc="upper center", ncol=max(1, len(methods)), fontsize=8, frameon=False)
    ax.grid(axis="y", alpha=0.3)
    ax.set_axisbelow(True)
    return _save(fig, Path(path))


def plot_planning_time(
    frame: pd.DataFrame, path: Path | str, *, methods: Sequence[str], title: str
) -> Path:
    """Box plots of planning time per (task, distractors), side by side per method."""
    groups, fig, ax, width, x = _grouped_axes(frame, methods)
    handles = []
    for i, method in enumerate(methods):
        data, positions = [], []
        for gi, (t, d) in enumerate(groups):
            cell = frame[
                (frame["task"] == t) & (frame["distractors"] == d) & (frame["method"] == method)
            ]
            values = pd.to_numeric(cell["planning_time_s"], errors="coerce").dropna().to_numpy()
            if len(values):
                data.append(values)
                positions.append(x[gi] - 0.4 + width * (i + 0.5))
        if data:
            parts = ax.boxplot(
                data, positions=positions, widths=width * 0.8, patch_artist=True,
                showfliers=True, flierprops={"markersize": 3},
            )  # fmt: skip
            for box in parts["boxes"]:
                box.set_facecolor(_color(method, i))
                box.set_alpha(0.8)
            for median in parts["medians"]:
                median.set_color("black")
            handles.append(plt.Rectangle((0, 0), 1, 1, color=_color(method, i), label=method))
    ax.set_xticks(x, [f"Task {t}\n{d} extra" for t, d in groups])
    ax.set_xlim(-0.6, len(groups) - 0.4)
    ax.set_ylabel("planning time (s)")
    ax.set_ylim(bottom=0)
    ax.set_title(f"{title}: planning time (box: quartiles, line: median)")
    if handles:
        ax.legend(handles=handles, loc="upper left", fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    ax.set_axisbelow(True)
    return _save(fig, Path(path))


def plot_sensitivity(
    table: pd.DataFrame, path: Path | str, *, parameter: str, methods: Sequence[str], title: str
) -> Path:
    """Success per method against a world parameter: one panel per task (both extra-object counts
    pooled), 95% Wilson intervals as error bars. `table` has the columns of
    :func:`afford.experiments.sensitivity.sensitivity_table`."""
    tasks = sorted(int(t) for t in table["task"].unique()) if not table.empty else []
    fig, axes = plt.subplots(1, max(1, len(tasks)), figsize=(4.2 * max(1, len(tasks)), 3.8),
                             sharey=True, squeeze=False)  # fmt: skip
    values = sorted(table["value"].unique()) if not table.empty else []
    span = (max(values) - min(values)) if len(values) > 1 else 1.0
    for ax, task in zip(axes[0], tasks, strict=False):
        for i, method in enumerate(methods):
            rows = table[(table["task"] == task) & (table["method"] == method)].sort_values("value")
            if rows.empty:
                continue
            shift = (i - (len(methods) - 1) / 2) * 0.012 * span  # keep the bars apart
            rate = 100 * rows["rate"].to_numpy()
            yerr = 100 * np.vstack([rows["rate"] - rows["ci_low"], rows["ci_high"] - rows["rate"]])
            ax.errorbar(rows["value"] + shift, rate, yerr=yerr, marker="o", capsize=3,
                        color=_color(method, i), label=method)  # fmt: skip
        n = sorted(set(table.loc[table["task"] == task, "n"]))
        ax.set_title(f"Task {task} (n={'/'.join(map(str, n))} per point)")
        ax.set_xlabel(parameter)
        ax.set_xticks(values)
        ax.set_ylim(-5, 109)
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("success rate (%)")
    axes[0][0].legend(loc="lower left", fontsize=8)
    fig.suptitle(f"{title}: success against {parameter} (95% Wilson intervals)")
    return _save(fig, Path(path))
