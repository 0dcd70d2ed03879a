"""Results tables from episode records: success rates with Wilson intervals, paired comparisons,
failure breakdown, timing. Everything is a pure function of the set of episodes (sorted by key
first), so an interrupted-and-resumed sweep writes the same tables as an uninterrupted one.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Sequence
from pathlib import Path

import pandas as pd

from afford.experiments.stats import compare_paired, wilson_interval
from afford.experiments.store import atomic_write_text
from afford.experiments.types import EpisodeResult

TABLE_COLUMNS = [
    "task", "distractors", "method", "n", "successes", "rate", "ci_low", "ci_high",
    "centre_n", "centre_successes",
]  # fmt: skip
"""`centre_*`: the episodes that recorded Task 1's centre rule, and how many passed it (the
stated footprint rule decides `successes`)."""
BY_TYPE_COLUMNS = ["task", "target", "method", "n", "successes", "rate", "ci_low", "ci_high"]
STEP_COLUMNS = ["task", "method", "failed_step", "failed_action", "count"]
FAILURE_COLUMNS = [
    "task", "distractors", "method", "failed_step", "failed_action", "reason", "count",
]  # fmt: skip
KEY = ["task", "distractors", "method", "run"]


def results_frame(results: Iterable[EpisodeResult]) -> pd.DataFrame:
    """One row per episode, sorted by (task, distractors, method, run)."""
    rows = [r.to_dict() for r in results]
    columns = list(EpisodeResult.__dataclass_fields__)
    frame = pd.DataFrame(rows, columns=columns)
    if frame.empty:
        return frame.assign(centre=pd.Series(dtype=object))
    frame["centre"] = [r.get("centre") if isinstance(r, dict) else None for r in frame["rules"]]
    return frame.sort_values(KEY, kind="stable").reset_index(drop=True)


def _method_order(frame: pd.DataFrame, methods: Sequence[str] | None) -> list[str]:
    present = list(dict.fromkeys(sorted(frame["method"]))) if not frame.empty else []
    if methods is None:
        return present
    return [m for m in methods if m in present] + [m for m in present if m not in methods]


def success_table(frame: pd.DataFrame, methods: Sequence[str] | None = None) -> pd.DataFrame:
    """Per cell: n, successes, rate and its 95% Wilson interval."""
    rows = []
    if not frame.empty:
        order = {m: i for i, m in enumerate(_method_order(frame, methods))}
        for (task, distractors, method), cell in frame.groupby(
            ["task", "distractors", "method"], sort=False
        ):
            n, k = len(cell), int(cell["success"].sum())
            low, high = wilson_interval(k, n)
            centre = cell["centre"].dropna().astype(bool)
            rows.append((task, distractors, method, n, k, k / n, low, high, len(centre),
                         int(centre.sum()), order[method]))  # fmt: skip
    table = pd.DataFrame(rows, columns=[*TABLE_COLUMNS, "_order"])
    table = table.sort_values(["task", "distractors", "_order"], kind="stable")
    return table.drop(columns="_order").reset_index(drop=True)


def paired_comparisons(frame: pd.DataFrame, methods: Sequence[str] | None = None) -> pd.DataFrame:
    """Per (task, distractors) and pair of methods (a, b): the runs both were run on, each
    method's successes on them, the discordant counts, and the exact McNemar p."""
    columns = [
        "task", "distractors", "method_a", "method_b", "n_pairs", "a_successes", "b_successes",
        "a_rate", "b_rate", "a_only", "b_only", "p_value",
    ]  # fmt: skip
    rows = []
    if not frame.empty:
        order = _method_order(frame, methods)
        for (task, distractors), cell in frame.groupby(["task", "distractors"], sort=True):
            outcome = {
                m: dict(zip(g["run"], g["success"], strict=True))
                for m, g in cell.groupby("method", sort=False)
            }
            for a, b in itertools.combinations([m for m in order if m in outcome], 2):
                runs = sorted(set(outcome[a]) & set(outcome[b]))
                if not runs:
                    continue
                c = compare_paired([outcome[a][r] for r in runs], [outcome[b][r] for r in runs])
                rows.append((
                    task, distractors, a, b, c.n_pairs, c.a_successes, c.b_successes,
                    c.a_successes / c.n_pairs, c.b_successes / c.n_pairs, c.a_only, c.b_only,
                    c.p_value,
                ))  # fmt: skip
    return pd.DataFrame(rows, columns=columns)


def failure_table(frame: pd.DataFrame) -> pd.DataFrame:
    """Counts of failed episodes per cell, failing step, failing action and reason."""
    if frame.empty:
        return pd.DataFrame(columns=FAILURE_COLUMNS)
    failed = frame.loc[~frame["success"].astype(bool), FAILURE_COLUMNS[:-1]].copy()
    failed["failed_step"] = failed["failed_step"].astype("Int64")
    failed = failed.fillna({"failed_action": "", "reason": ""})
    counts = (
        failed.groupby(FAILURE_COLUMNS[:-1], dropna=False, sort=True)
        .size()
        .reset_index(name="count")
    )
    return counts[FAILURE_COLUMNS].reset_index(drop=True)


def by_type_table(frame: pd.DataFrame, methods: Sequence[str] | None = None) -> pd.DataFrame:
    """Per task, target type and method (over both distractor counts): n, successes, rate and
    its 95% Wilson interval. Episodes that recorded no target type are left out."""
    rows = []
    known = frame[frame["target"].notna()] if not frame.empty else frame
    if not known.empty:
        order = {m: i for i, m in enumerate(_method_order(frame, methods))}
        for (task, target, method), cell in known.groupby(["task", "target", "method"], sort=False):
            n, k = len(cell), int(cell["success"].sum())
            low, high = wilson_interval(k, n)
            rows.append((task, target, method, n, k, k / n, low, high, order[method]))
    table = pd.DataFrame(rows, columns=[*BY_TYPE_COLUMNS, "_order"])
    table = table.sort_values(["task", "target", "_order"], kind="stable")
    return table.drop(columns="_order").reset_index(drop=True)


def step_table(frame: pd.DataFrame) -> pd.DataFrame:
    """Failed episodes per task, method, failing step and action (the stage "plan" when no plan
    was found; an empty action when the harness recorded the failure)."""
    if frame.empty:
        return pd.DataFrame(columns=STEP_COLUMNS)
    failed = frame.loc[~frame["success"].astype(bool), STEP_COLUMNS[:-1]].copy()
    failed["failed_step"] = failed["failed_step"].astype("Int64")
    failed = failed.fillna({"failed_action": ""})
    counts = failed.groupby(STEP_COLUMNS[:-1], dropna=False, sort=True).size().reset_index(name="count")
    return counts[STEP_COLUMNS].reset_index(drop=True)


def render_by_type(by_type: pd.DataFrame, steps: pd.DataFrame, *, title: str,
                   methods: Sequence[str]) -> str:
    """Success by target type x method per task, then where the failures happened."""
    lines = [
        f"# {title}",
        "",
        "Success per task and target type, over both extra-object counts: `rate% [lo–hi] (n)` with "
        "the 95% Wilson interval. Target types are balanced over a cell's runs.",
    ]
    cells = {(r.task, r.target, r.method): (r.successes, r.n) for r in by_type.itertuples()}
    for task in sorted(by_type["task"].unique()):
        lines += ["", f"## Task {task}", "", "| Target type | " + " | ".join(methods) + " |",
                  "|:---|" + ":---:|" * len(methods)]  # fmt: skip
        for target in sorted(by_type.loc[by_type["task"] == task, "target"].unique()):
            values = [format_cell(*cells[task, target, m]) if (task, target, m) in cells else "—"
                      for m in methods]  # fmt: skip
            lines.append(f"| {target} | " + " | ".join(values) + " |")
    lines += ["", "## Failures by step and action", "",
              "Failed episodes per task and method: `action@step: count` (step counted in the "
              "executed plan; `plan` when no plan was found).", "",
              "| Task | Method | Failures | Where |", "|---:|:---|---:|:---|"]  # fmt: skip
    for (task, method), group in steps.groupby(["task", "method"], sort=True):
        where = ", ".join(f"{_where(r.failed_action, r.failed_step)}: {r.count}" for r in group.itertuples())
        lines.append(f"| {task} | {method} | {int(group['count'].sum())} | {where} |")
    return "\n".join(lines) + "\n"


def _where(action: str, step) -> str:
    action = action or "harness"
    return action if pd.isna(step) else f"{action}@{step}"


def timing_table(frame: pd.DataFrame, methods: Sequence[str] | None = None) -> pd.DataFrame:
    """Per cell: median, mean and 90th percentile of planning and execution time (seconds), over
    the episodes that report them (a timed-out or crashed episode has none)."""
    rows = []
    if not frame.empty:
        order = {m: i for i, m in enumerate(_method_order(frame, methods))}
        for (task, distractors, method), cell in frame.groupby(
            ["task", "distractors", "method"], sort=False
        ):
            row = {"task": task, "distractors": distractors, "method": method, "n": len(cell)}
            for name, col in (("planning", "planning_time_s"), ("execution", "execution_time_s")):
                values = pd.to_numeric(cell[col], errors="coerce").dropna()
                row[f"{name}_n"] = len(values)
                row[f"{name}_median_s"] = values.median() if len(values) else float("nan")
                row[f"{name}_mean_s"] = values.mean() if len(values) else float("nan")
                row[f"{name}_p90_s"] = values.quantile(0.9) if len(values) else float("nan")
            row["_order"] = order[method]
            rows.append(row)
    if not rows:
        return pd.DataFrame(columns=["task", "distractors", "method", "n"])
    table = pd.DataFrame(rows).sort_values(["task", "distractors", "_order"], kind="stable")
    return table.drop(columns="_order").reset_index(drop=True)


def format_cell(successes: int, n: int) -> str:
    """`rate% [lo–hi] (n)`, percentages rounded to integers, the interval 95% Wilson."""
    low, high = wilson_interval(successes, n)
    return f"{round(100 * successes / n)}% [{round(100 * low)}–{round(100 * high)}] ({n})"


def format_p(p: float) -> str:
    return "<0.001" if p < 0.001 else f"{p:.3f}"


def render_markdown(
    table: pd.DataFrame,
    comparisons: pd.DataFrame,
    *,
    title: str,
    tasks: Sequence[int] | None = None,
) -> str:
    """The paper's layout: rows distractors x method, columns tasks; then the paired tests."""
    tasks = list(tasks) if tasks is not None else sorted(table["task"].unique())
    centre = {(r.task, r.distractors, r.method): (r.centre_successes, r.centre_n)
              for r in table.itertuples() if r.centre_n}  # fmt: skip
    centre_tasks = sorted({t for t, _, _ in centre})
    lines = [
        f"# {title}",
        "",
        "Success rate per cell: `rate% [lo–hi] (n)`, with the 95% Wilson interval and the number "
        "of runs n.",
        "",
        "| Extra objects | Method | " + " | ".join(_column(t) for t in tasks)
        + "".join(f" | Task {t} (centre rule)" for t in centre_tasks) + " |",
        "|---:|:---|" + ":---:|" * (len(tasks) + len(centre_tasks)),
    ]
    if centre_tasks:
        lines[2:2] = [
            "Task 1 is judged by the footprint rule (the whole footprint in the goal region); the "
            "centre-rule column judges the same episodes by the box centre alone.",
            "",
        ]
    cells = {(r.task, r.distractors, r.method): (r.successes, r.n) for r in table.itertuples()}
    rows = list(dict.fromkeys((r.distractors, r.method) for r in table.itertuples()))
    rows.sort(key=lambda dm: dm[0])  # stable: methods keep the table's order
    for distractors, method in rows:
        values = []
        for t in tasks:
            cell = cells.get((t, distractors, method))
            values.append(format_cell(*cell) if cell else "—")
        for t in centre_tasks:
            cell = centre.get((t, distractors, method))
            values.append(format_cell(*cell) if cell else "—")
        lines.append(f"| {distractors} | {method} | " + " | ".join(values) + " |")
    for (a, b), group in comparisons.groupby(["method_a", "method_b"], sort=False):
        lines += [
            "",
            f"## Paired comparison: {a} vs {b}",
            "",
            f"Run r of a cell uses the same scene seed for both methods. `{a} only` counts runs "
            f"that {a} solved and {b} did not; p is the exact two-sided McNemar test on these "
            "discordant pairs.",
            "",
            f"| Task | Extra objects | Pairs | {a} | {b} | {a} only | {b} only | McNemar p |",
            "|---:|---:|---:|---:|---:|---:|---:|---:|",
        ]
        for r in group.itertuples():
            lines.append(
                f"| {r.task} | {r.distractors} | {r.n_pairs} | {round(100 * r.a_rate)}% | "
                f"{round(100 * r.b_rate)}% | {r.a_only} | {r.b_only} | {format_p(r.p_value)} |"
            )
    return "\n".join(lines) + "\n"


def _column(task: int) -> str:
    from afford.tasks import TASKS

    known = TASKS.get(task)
    return f"Task {task} (beyond the paper)" if known is not None and known.beyond_paper else f"Task {task}"


def _csv(frame: pd.DataFrame) -> str:
    return frame.to_csv(index=False, float_format="%.6g", lineterminator="\n")


def write_tables(
    results: Iterable[EpisodeResult],
    out_dir: Path | str,
    *,
    title: str,
    tasks: Sequence[int] | None = None,
    methods: Sequence[str] | None = None,
) -> dict[str, Path]:
    """Write table.csv, table.md, failures.csv, failure_steps.csv, by_type.csv, by_type.md and
    timing.csv atomically; return their paths."""
    out_dir = Path(out_dir)
    frame = results_frame(results)
    table = success_table(frame, methods)
    comparisons = paired_comparisons(frame, methods)
    paths = {
        "table_csv": atomic_write_text(out_dir / "table.csv", _csv(table)),
        "table_md": atomic_write_text(
            out_dir / "table.md", render_markdown(table, comparisons, title=title, tasks=tasks)
        ),
        "failures_csv": atomic_write_text(out_dir / "failures.csv", _csv(failure_table(frame))),
        "timing_csv": atomic_write_text(out_dir / "timing.csv", _csv(timing_table(frame, methods))),
    }
    by_type, steps = by_type_table(frame, methods), step_table(frame)
    order = _method_order(frame, methods)
    paths["by_type_csv"] = atomic_write_text(out_dir / "by_type.csv", _csv(by_type))
    paths["failure_steps_csv"] = atomic_write_text(out_dir / "failure_steps.csv", _csv(steps))
    paths["by_type_md"] = atomic_write_text(
        out_dir / "by_type.md",
        render_by_type(by_type, steps, title=f"{title.split(':')[0]}: success by target type",
                       methods=order),
    )
    return paths
