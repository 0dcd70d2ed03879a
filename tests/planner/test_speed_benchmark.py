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


def test_interleaved_toy_schedule_runs_each_seed_at_every_size_in_alternating_order():
    from afford.benchmarks.planner import toy_schedule

    assert toy_schedule([0, 100], 3, "interleaved") == [(0, 0), (0, 100), (1, 100), (1, 0), (2, 0), (2, 100)]
    assert toy_schedule([0, 100], 2, "blocked") == [(0, 0), (1, 0), (0, 100), (1, 100)]


def _toy(extra, times, searches):
    return [Row("toy", "afford holding", "focused", extra, s, t, True, k, t / 2) for s, (t, k) in
            enumerate(zip(times, searches, strict=True))]  # fmt: skip


def test_toy_ratio_lines_give_the_target_on_medians_and_the_per_seed_ratios():
    from afford.benchmarks.planner import ratio_lines

    small = _toy(0, [0.10, 0.20, 0.40], [2, 2, 7])
    large = _toy(100, [0.12, 0.50, 0.44], [2, 5, 7])
    out = "\n".join(ratio_lines("afford holding", small, large))
    assert "focused(100) / focused(0) = 2.20" in out  # medians 0.44 / 0.20
    assert "<= 1.5x: 2.2x -> NOT met" in out
    assert "per seed: median 1.20 (q1-q3 1.15-1.85, n=3)" in out  # 1.2, 2.5, 1.1
    assert "seeds with equal searches: 1.15 (2 of 3)" in out  # seeds 0 and 2: 1.2 and 1.1
    assert "cpu medians 2.20" in out


def test_report_prints_the_toy_ratio_lines_from_recorded_rows(capsys):
    report(_toy(0, [0.1, 0.1], [2, 2]) + _toy(100, [0.12, 0.13], [2, 2]), {})
    out = capsys.readouterr().out
    assert "afford holding focused(100) / focused(0) <= 1.5x: 1.25x -> met" in out
    assert "per seed: median 1.25" in out
