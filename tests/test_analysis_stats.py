"""kat.analysis.stats: Mann-Whitney U against scipy and hand enumeration, Cohen's d by hand, and the
degenerate cases (empty, tied, non-finite, zero variance) the study's tables run into."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy import stats as sps

from kat.analysis.stats import ALPHA, cohens_d, compare, mann_whitney, min_p_value


def _exact_two_sided_p(a, b) -> tuple[float, float]:
    """(U of ``a``, exact two-sided p) by enumerating every split of the pooled values into samples of
    the original sizes (ties count one half, as in U)."""
    pooled = [float(x) for x in list(a) + list(b)]
    n_a = len(a)

    def u_of(first: list[float], second: list[float]) -> float:
        return sum((x > y) + 0.5 * (x == y) for x in first for y in second)

    u = u_of(pooled[:n_a], pooled[n_a:])
    centre = n_a * (len(pooled) - n_a) / 2.0
    splits = []
    for chosen in itertools.combinations(range(len(pooled)), n_a):
        rest = [pooled[i] for i in range(len(pooled)) if i not in set(chosen)]
        splits.append(u_of([pooled[i] for i in chosen], rest))
    # a tolerance keeps floating half-counts from splitting equally extreme splits
    extreme = sum(abs(s - centre) >= abs(u - centre) - 1e-9 for s in splits)
    return float(u), extreme / len(splits)


# ---- Mann-Whitney ----


@pytest.mark.parametrize(
    ("n_a", "n_b", "tied"),
    [
        (3, 4, False),
        (5, 5, False),
        (8, 8, False),
        (10, 7, False),
        (20, 25, False),
        (6, 6, True),
        (15, 12, True),
    ],
)
def test_mann_whitney_is_scipys_two_sided_test(n_a, n_b, tied):
    rng = np.random.default_rng(n_a * 100 + n_b)
    a = rng.normal(0.3, 1.0, n_a)
    b = rng.normal(0.0, 1.0, n_b)
    if tied:
        a, b = np.round(a), np.round(b)
        assert len(np.unique(np.concatenate([a, b]))) < n_a + n_b  # the samples really have ties
    expected = sps.mannwhitneyu(a, b, alternative="two-sided")
    u, p = mann_whitney(a, b)
    assert u == pytest.approx(float(expected.statistic))
    if tied and math.comb(n_a + n_b, n_a) <= 5000:
        # small tied samples: the exact permutation p, by enumeration of every split
        assert (u, p) == pytest.approx(_exact_two_sided_p(a, b), rel=1e-9)
    else:
        assert p == pytest.approx(float(expected.pvalue), rel=1e-12)
    # U is the statistic of the first sample: swapping the samples gives n_a n_b - U, same p
    u_swapped, p_swapped = mann_whitney(b, a)
    assert u_swapped == pytest.approx(n_a * n_b - u)
    assert p_swapped == pytest.approx(p, rel=1e-12)


def test_mann_whitney_hand_worked_separated_samples():
    # every a below every b: U = 0; of the C(6, 3) = 20 splits only this one and its mirror are as extreme
    u, p = mann_whitney([1, 2, 3], [4, 5, 6])
    assert (u, p) == pytest.approx((0.0, 0.1))
    assert _exact_two_sided_p([1, 2, 3], [4, 5, 6]) == pytest.approx((0.0, 0.1))
    assert math.comb(6, 3) == 20


@pytest.mark.parametrize(
    ("a", "b"),
    [([1, 3, 5], [2, 4, 6]), ([1, 2, 6], [3, 4, 5]), ([2, 7, 9, 10], [1, 3, 4, 5, 8]), ([5, 1], [2, 3, 4])],
)
def test_mann_whitney_matches_enumeration_of_all_splits(a, b):
    u, p = mann_whitney(a, b)
    expected_u, expected_p = _exact_two_sided_p(a, b)
    assert u == pytest.approx(expected_u)
    assert p == pytest.approx(expected_p)


def test_mann_whitney_all_values_tied_gives_p_one():
    u, p = mann_whitney([0.5, 0.5, 0.5], [0.5, 0.5])
    assert p == 1.0
    assert u == pytest.approx(3.0)  # n_a n_b / 2


def test_mann_whitney_empty_sample_gives_nan():
    for a, b in (([], [1.0, 2.0]), ([1.0, 2.0], []), ([], []), ([math.nan], [1.0, 2.0])):
        u, p = mann_whitney(a, b)
        assert math.isnan(u) and math.isnan(p)


def test_mann_whitney_drops_non_finite_values():
    a, b = [1.0, math.nan, 2.0, math.inf, 7.0], [3.0, -math.inf, 4.0, 5.0, math.nan]
    assert mann_whitney(a, b) == mann_whitney([1.0, 2.0, 7.0], [3.0, 4.0, 5.0])
    expected = sps.mannwhitneyu([1.0, 2.0, 7.0], [3.0, 4.0, 5.0], alternative="two-sided")
    assert mann_whitney(a, b) == pytest.approx((expected.statistic, expected.pvalue))


# ---- Cohen's d ----


def test_cohens_d_hand_computation_with_pooled_sd():
    a, b = [1.0, 2.0, 3.0, 4.0], [2.0, 4.0, 6.0]
    # var_a = 5/3 (n - 1 = 3), var_b = 4 (n - 1 = 2): pooled = (3 * 5/3 + 2 * 4) / 5 = 2.6
    expected = (2.5 - 4.0) / math.sqrt(2.6)
    assert cohens_d(a, b) == pytest.approx(expected)
    assert cohens_d(b, a) == pytest.approx(-expected)


def test_cohens_d_sign_is_positive_when_a_is_larger():
    assert cohens_d([5.0, 6.0, 7.0], [1.0, 2.0, 4.0]) > 0
    assert cohens_d([1.0, 2.0, 4.0], [5.0, 6.0, 7.0]) < 0


def test_cohens_d_one_value_in_a_sample_uses_the_other_samples_variance():
    # pooled = (0 + 1 * var([1, 3])) / (1 + 2 - 2) = 2
    assert cohens_d([5.0], [1.0, 3.0]) == pytest.approx(3.0 / math.sqrt(2.0))


def test_cohens_d_degenerate_cases():
    assert cohens_d([2.0, 2.0], [2.0, 2.0]) == 0.0
    assert cohens_d([3.0, 3.0], [1.0, 1.0]) == math.inf
    assert cohens_d([1.0, 1.0], [3.0, 3.0]) == -math.inf
    assert math.isnan(cohens_d([1.0], [2.0]))  # no degree of freedom for a variance
    assert math.isnan(cohens_d([], [1.0, 2.0, 3.0]))
    # non-finite values are dropped before anything is computed
    assert cohens_d([1.0, 2.0, math.nan, 3.0, 4.0], [2.0, math.inf, 4.0, 6.0]) == pytest.approx(
        cohens_d([1.0, 2.0, 3.0, 4.0], [2.0, 4.0, 6.0])
    )


# ---- the smallest attainable p ----


def test_min_p_value_hand_values():
    assert min_p_value(2, 2) == pytest.approx(1 / 3)
    assert min_p_value(5, 5) == pytest.approx(2 / 252)
    assert min_p_value(20, 20) == pytest.approx(2 / math.comb(40, 20))
    assert min_p_value(20, 20) < 1e-10
    assert min_p_value(1, 1) == 1.0
    assert min_p_value(1, 3) == pytest.approx(0.5)
    assert math.isnan(min_p_value(0, 4))


@pytest.mark.parametrize(("n_a", "n_b"), [(2, 2), (2, 3), (3, 3), (4, 4), (3, 5), (5, 5)])
def test_min_p_value_is_the_p_of_fully_separated_samples(n_a, n_b):
    a = np.arange(n_a, dtype=float) + 100.0
    b = np.arange(n_b, dtype=float)
    assert mann_whitney(a, b)[1] == pytest.approx(min_p_value(n_a, n_b))


# ---- compare ----


def test_compare_separated_large_samples():
    c = compare(np.arange(10.0) + 10.0, np.arange(10.0))
    assert (c.n_a, c.n_b) == (10, 10)
    assert (c.mean_a, c.mean_b) == pytest.approx((14.5, 4.5))
    assert c.u == 100.0
    assert c.p < ALPHA and c.significant
    assert c.can_be_significant
    assert c.direction == 1
    assert c.d > 0
    assert c.min_p == pytest.approx(min_p_value(10, 10))
    assert compare(np.arange(10.0), np.arange(10.0) + 10.0).direction == -1


def test_compare_small_samples_cannot_be_significant():
    c = compare([4.0, 5.0, 6.0], [1.0, 2.0, 3.0])
    assert c.p == pytest.approx(0.1)
    assert not c.significant
    assert not c.can_be_significant
    assert c.direction == 1


def test_compare_equal_means_and_empty_samples():
    c = compare([1.0, 2.0, 3.0], [3.0, 2.0, 1.0])
    assert c.direction == 0
    assert not c.significant
    empty = compare([], [1.0, 2.0])
    assert empty.n_a == 0 and math.isnan(empty.mean_a) and math.isnan(empty.p)
    assert empty.direction == 0
    assert not empty.significant and not empty.can_be_significant
    dropped = compare([1.0, math.nan], [math.inf, 2.0, 3.0])
    assert (dropped.n_a, dropped.n_b) == (1, 2)
