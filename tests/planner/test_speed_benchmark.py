"""The planner benchmark's bookkeeping: rows round-trip through CSV, and the baseline comparison."""

from afford.benchmarks.planner import (
    Row,
    baseline_line,
    baseline_times,
    read_rows,
    report,
    summarize,
    write_rows,
)


def _rows(times, method="hand", problem="task 2"):
    return [Row("task", problem, method, 20, seed, t, t < 5, 4) for seed, t in enumerate(times)]


def test_rows_round_trip_through_csv(tmp_path):
    rows = _rows([0.1, 0.25, 7.5]) + [Row("toy", "1-D blocker", "focused", 100, 0, 0.3, True, 3)]
    write_rows(tmp_path / "r.csv", rows)
    assert read_rows(tmp_path / "r.csv") == rows


def test_summary_counts_solves_over_five_seconds():
    s = summarize([0.1, 0.2, 5.5, 9.0, 0.3])
    assert (s.median, s.max, s.over, s.n) == (0.3, 9.0, 2, 5)


def test_baseline_line_gives_the_ratio_of_medians():
    base = baseline_times(_rows([0.2, 0.4, 0.6]))
    line = baseline_line(summarize([0.1, 0.2, 0.3]), base[("task", "task 2", "hand", 20)])
    assert "median 0.400s" in line and "= 0.50" in line
    assert baseline_line(summarize([0.1]), None) is None


def test_report_prints_targets_and_the_tail_verdict(capsys):
    report(_rows([0.1, 0.2, 6.0]), {})
    out = capsys.readouterr().out
    assert "Task 2 hand median <= 0.3s: 0.2s -> met" in out
    assert "Task 2 hand episodes over 5 s <= 0: 1 -> NOT met" in out


def test_rows_keep_their_cpu_time_and_old_files_without_it_still_read(tmp_path):
    rows = [Row("task", "task 3", "hand", 20, 0, 0.5, True, 2, 0.125)]
    write_rows(tmp_path / "r.csv", rows)
    assert read_rows(tmp_path / "r.csv") == rows
    old = tmp_path / "old.csv"  # written before the cpu_s column existed
    old.write_text("part,problem,method,extra,seed,time_s,solved,searches\ntask,task 3,hand,20,0,0.5,True,2\n")
    assert read_rows(old)[0].cpu_s is None


def test_baseline_line_gives_the_ratio_of_cpu_medians_where_both_have_them():
    before = [Row("task", "task 3", "hand", 20, s, 1.0, True, 2, c) for s, c in enumerate([0.2, 0.4, 0.6])]
    base = baseline_times(before)
    key = ("task", "task 3", "hand", 20)
    line = baseline_line(summarize([1.0]), base[key], 0.2, base[("cpu", *key)])
    assert "cpu 0.400s, now / baseline = 0.50" in line
    assert "cpu" not in baseline_line(summarize([1.0]), base[key])
