import pandas as pd

from afford.experiments import plots, tables
from afford.experiments.types import EpisodeError, EpisodeResult, EpisodeSpec


def _results(outcomes: dict[tuple[int, int, str], list[bool]]) -> list[EpisodeResult]:
    results = []
    for (task, distractors, method), successes in outcomes.items():
        for run, ok in enumerate(successes):
            spec = EpisodeSpec(task=task, distractors=distractors, method=method, run=run, seed=run)
            if ok:
                results.append(EpisodeResult.from_spec(spec, success=True, planning_time_s=1.0 + run,
                                                       execution_time_s=2.0))  # fmt: skip
            else:
                results.append(EpisodeResult.from_spec(
                    spec, success=False, failed_step=2, failed_action="drop",
                    reason="object left the region", planning_time_s=1.0, execution_time_s=2.0,
                ))  # fmt: skip
    return results


SEVEN = [True] * 7 + [False] * 3
OUTCOMES = {
    (1, 0, "hand"): SEVEN,
    (1, 0, "learned"): [True] * 10,
    (2, 0, "hand"): [False] * 10,
    (2, 0, "learned"): SEVEN,
    (1, 20, "hand"): [True] + [False] * 9,
    (1, 20, "learned"): [False] + [True] * 9,
}


def test_table_csv_has_the_documented_columns_and_wilson_intervals(tmp_path):
    paths = tables.write_tables(
        _results(OUTCOMES), tmp_path, title="t", methods=["hand", "learned"]
    )
    table = pd.read_csv(paths["table_csv"])
    assert list(table.columns) == tables.TABLE_COLUMNS
    row = table[(table.task == 1) & (table.distractors == 0) & (table.method == "hand")].iloc[0]
    assert (row.n, row.successes, row.rate) == (10, 7, 0.7)
    assert round(row.ci_low, 3) == 0.397 and round(row.ci_high, 3) == 0.892
    assert list(zip(table.task, table.distractors, table.method, strict=True)) == [
        (1, 0, "hand"), (1, 0, "learned"), (1, 20, "hand"), (1, 20, "learned"),
        (2, 0, "hand"), (2, 0, "learned"),
    ]  # fmt: skip


def test_table_md_is_laid_out_like_the_paper(tmp_path):
    paths = tables.write_tables(_results(OUTCOMES), tmp_path, title="Table 1", tasks=[1, 2, 3],
                                methods=["hand", "learned"])  # fmt: skip
    lines = paths["table_md"].read_text().splitlines()
    assert lines[0] == "# Table 1"
    header = lines.index("| Extra objects | Method | Task 1 | Task 2 | Task 3 |")
    rows = lines[header + 2 : header + 6]
    assert rows == [
        "| 0 | hand | 70% [40–89] (10) | 0% [0–28] (10) | — |",
        "| 0 | learned | 100% [72–100] (10) | 70% [40–89] (10) | — |",
        "| 20 | hand | 10% [2–40] (10) | — | — |",
        "| 20 | learned | 90% [60–98] (10) | — | — |",
    ]
    assert lines[header + 6] == ""
    assert "## Paired comparison: hand vs learned" in lines
    # (1, 20): hand solved run 0 only, learned all but run 0 -> discordant 1 vs 9, p = 2*10/1024
    assert "| 1 | 20 | 10 | 10% | 90% | 1 | 9 | 0.021 |" in lines
    assert "| 1 | 0 | 10 | 70% | 100% | 0 | 3 | 0.250 |" in lines
    assert "| 2 | 0 | 10 | 0% | 70% | 0 | 7 | 0.016 |" in lines


def test_paired_comparison_uses_only_runs_both_methods_ran():
    outcomes = {(1, 0, "hand"): [True, False, True], (1, 0, "learned"): [True, True]}
    frame = tables.results_frame(_results(outcomes))
    [row] = tables.paired_comparisons(frame, ["hand", "learned"]).itertuples()
    assert (row.n_pairs, row.a_successes, row.b_successes, row.a_only, row.b_only) == (
        2,
        1,
        2,
        0,
        1,
    )


def test_failures_csv_counts_cell_step_and_reason(tmp_path):
    results = _results({(1, 0, "hand"): SEVEN})
    spec = EpisodeSpec(task=1, distractors=0, method="hand", run=10, seed=10)
    results.append(EpisodeResult.harness_failure(spec, EpisodeError.TIMEOUT, "timeout: 5 s"))
    paths = tables.write_tables(results, tmp_path, title="t")
    failures = pd.read_csv(paths["failures_csv"], keep_default_na=False)
    assert list(failures.columns) == tables.FAILURE_COLUMNS
    assert failures.to_dict("records") == [
        {"task": 1, "distractors": 0, "method": "hand", "failed_step": "2", "failed_action": "drop",
         "reason": "object left the region", "count": 3},
        {"task": 1, "distractors": 0, "method": "hand", "failed_step": "", "failed_action": "",
         "reason": "timeout: 5 s", "count": 1},
    ]  # fmt: skip


def test_timing_csv_summarises_planning_and_execution_per_cell(tmp_path):
    results = _results({(1, 0, "hand"): [True] * 5})  # planning 1..5 s
    spec = EpisodeSpec(task=1, distractors=0, method="hand", run=5, seed=5)
    results.append(EpisodeResult.harness_failure(spec, EpisodeError.CRASH, "crash"))  # no times
    paths = tables.write_tables(results, tmp_path, title="t")
    [row] = pd.read_csv(paths["timing_csv"]).to_dict("records")
    assert (row["n"], row["planning_n"]) == (6, 5)
    assert (row["planning_median_s"], row["planning_mean_s"]) == (3.0, 3.0)
    assert row["planning_p90_s"] == 4.6
    assert row["execution_median_s"] == 2.0


def test_plots_are_pngs(tmp_path):
    frame = tables.results_frame(_results(OUTCOMES))
    table = tables.success_table(frame, ["hand", "learned"])
    for path in (
        plots.plot_success(table, tmp_path / "success.png", methods=["hand", "learned"], title="t"),
        plots.plot_planning_time(
            frame, tmp_path / "planning_time.png", methods=["hand", "learned"], title="t"
        ),  # fmt: skip
    ):
        assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["planning_time.png", "success.png"]


def _typed(task, method, run, target, ok, *, centre=None, step=None, action=None):
    spec = EpisodeSpec(task=task, distractors=0, method=method, run=run, seed=run, target_type=target)
    rules = {} if centre is None else {"footprint": ok, "centre": centre}
    return EpisodeResult.from_spec(spec, success=ok, target=target, rules=rules,
                                   failed_step=step, failed_action=action)


def test_by_type_table_counts_each_target_type_per_method_with_wilson_intervals(tmp_path):
    results = [
        _typed(1, "hand", 0, "plank", False, centre=True, step=4, action="drop"),
        _typed(1, "hand", 1, "cube", True, centre=True),
        _typed(1, "careful", 0, "plank", True, centre=True),
        _typed(1, "careful", 1, "cube", True, centre=True),
        _typed(2, "hand", 0, "duck", False, step=None, action="plan"),
    ]
    paths = tables.write_tables(results, tmp_path, title="T", methods=["hand", "careful"])
    by_type = pd.read_csv(paths["by_type_csv"])
    assert list(by_type.columns) == tables.BY_TYPE_COLUMNS
    plank = by_type[(by_type.task == 1) & (by_type.target == "plank")]
    assert list(plank.method) == ["hand", "careful"] and list(plank.successes) == [0, 1]
    assert list(plank.n) == [1, 1]
    md = paths["by_type_md"].read_text()
    assert "| plank | 0% [0–79] (1) | 100% [21–100] (1) |" in md
    assert "| 1 | hand | 1 | drop@4: 1 |" in md and "| 2 | hand | 1 | plan: 1 |" in md
    steps = pd.read_csv(paths["failure_steps_csv"])
    assert list(steps.columns) == tables.STEP_COLUMNS and steps["count"].sum() == 2


def test_task_1_tables_report_the_centre_rule_beside_the_footprint_rule(tmp_path):
    results = [
        _typed(1, "hand", 0, "plank", False, centre=True, step=4, action="drop"),
        _typed(1, "hand", 1, "cube", True, centre=True),
    ]
    paths = tables.write_tables(results, tmp_path, title="T", tasks=[1], methods=["hand"])
    table = pd.read_csv(paths["table_csv"])
    assert (table.successes[0], table.centre_successes[0], table.centre_n[0]) == (1, 2, 2)
    md = paths["table_md"].read_text()
    assert "| Extra objects | Method | Task 1 | Task 1 (centre rule) |" in md
    assert "| 0 | hand | 50% [9–91] (2) | 100% [34–100] (2) |" in md


def test_task_columns_beyond_the_paper_are_marked(tmp_path):
    rows = _results({(1, 0, "hand"): [True, False], (4, 0, "hand"): [True, True]})
    paths = tables.write_tables(rows, tmp_path, title="t", tasks=[1, 4])
    header = next(line for line in paths["table_md"].read_text().splitlines() if line.startswith("| Extra"))
    assert "| Task 1 |" in header and "| Task 4 (beyond the paper) |" in header
