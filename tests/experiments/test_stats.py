import pytest

from afford.experiments.stats import compare_paired, mcnemar_exact, wilson_interval


@pytest.mark.parametrize(
    ("successes", "n", "low", "high"),
    [(7, 10, 0.397, 0.892), (0, 10, 0.0, 0.278), (10, 10, 0.722, 1.0), (5, 10, 0.237, 0.763),
     (50, 100, 0.404, 0.596)],
)  # fmt: skip
def test_wilson_interval_matches_known_values(successes, n, low, high):
    lo, hi = wilson_interval(successes, n)
    assert lo == pytest.approx(low, abs=5e-4)
    assert hi == pytest.approx(high, abs=5e-4)


def test_wilson_interval_is_exact_at_the_edges_and_vacuous_without_data():
    assert wilson_interval(0, 10)[0] == 0.0
    assert wilson_interval(10, 10)[1] == 1.0
    assert wilson_interval(0, 0) == (0.0, 1.0)


def test_wilson_interval_rejects_impossible_counts():
    with pytest.raises(ValueError):
        wilson_interval(11, 10)
    with pytest.raises(ValueError):
        wilson_interval(-1, 10)


def test_mcnemar_exact_matches_binomial_tail():
    # 1 vs 6 discordant pairs: p = 2 * P(X <= 1 | n=7, 1/2) = 2 * 8/128
    assert mcnemar_exact(1, 6) == pytest.approx(0.125)
    assert mcnemar_exact(6, 1) == pytest.approx(0.125)
    assert mcnemar_exact(0, 10) == pytest.approx(2 / 1024)
    assert mcnemar_exact(3, 3) == pytest.approx(1.0)
    assert mcnemar_exact(0, 0) == 1.0


def test_compare_paired_counts_discordant_runs_only():
    a = [True, True, False, False, True]
    b = [True, False, True, True, True]
    c = compare_paired(a, b)
    assert (c.n_pairs, c.a_successes, c.b_successes, c.a_only, c.b_only) == (5, 3, 4, 1, 2)
    assert c.p_value == pytest.approx(1.0)
    with pytest.raises(ValueError):
        compare_paired([True], [True, False])
