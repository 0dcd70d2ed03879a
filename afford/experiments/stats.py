"""Statistics for success rates: Wilson score intervals and the exact McNemar test for pairs."""

from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.stats import binomtest, norm


def wilson_interval(successes: int, n: int, *, confidence: float = 0.95) -> tuple[float, float]:
    """The Wilson score interval for a binomial proportion. With n == 0 it is (0, 1)."""
    if n < 0 or not 0 <= successes <= n:
        raise ValueError(f"need 0 <= successes <= n, got {successes}/{n}")
    if n == 0:
        return (0.0, 1.0)
    z = float(norm.ppf(0.5 + confidence / 2))
    p = successes / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    low, high = max(0.0, centre - half), min(1.0, centre + half)
    # exact at the edges (avoid 1e-17 noise)
    if successes == 0:
        low = 0.0
    if successes == n:
        high = 1.0
    return (low, high)


@dataclass(frozen=True)
class PairedComparison:
    """Paired outcomes of methods A and B on the same runs.

    `a_only` counts runs A solved and B did not; `b_only` the reverse. The exact McNemar test is
    a two-sided binomial test of a_only against a_only + b_only discordant pairs at p = 1/2."""

    n_pairs: int
    a_successes: int
    b_successes: int
    a_only: int
    b_only: int
    p_value: float

    @property
    def discordant(self) -> int:
        return self.a_only + self.b_only


def mcnemar_exact(a_only: int, b_only: int) -> float:
    """Two-sided exact McNemar p-value from the discordant counts (1.0 when there are none)."""
    if a_only < 0 or b_only < 0:
        raise ValueError("discordant counts must be >= 0")
    n = a_only + b_only
    if n == 0:
        return 1.0
    return float(binomtest(a_only, n, 0.5, alternative="two-sided").pvalue)


def compare_paired(a: list[bool], b: list[bool]) -> PairedComparison:
    """Compare two equally long lists of outcomes, element i of each being the same run."""
    if len(a) != len(b):
        raise ValueError(f"paired outcomes must have equal length, got {len(a)} and {len(b)}")
    a_only = sum(1 for x, y in zip(a, b, strict=True) if x and not y)
    b_only = sum(1 for x, y in zip(a, b, strict=True) if y and not x)
    return PairedComparison(
        n_pairs=len(a),
        a_successes=sum(map(bool, a)),
        b_successes=sum(map(bool, b)),
        a_only=a_only,
        b_only=b_only,
        p_value=mcnemar_exact(a_only, b_only),
    )
