"""postproc/mean_difference.py: Welch difference of batch means, multiplicity, power.

References: scipy's own Welch test (an independent implementation) for the statistic,
hand-worked Holm and Benjamini-Hochberg examples from their definitions, and Monte Carlo
for the error rate and the power the minimum detectable difference promises.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy import stats

from postproc.mean_difference import (
    benjamini_hochberg_adjusted,
    holm_adjusted,
    minimum_detectable_difference,
    welch_difference,
)


def test_welch_matches_scipy_with_unequal_batches_and_variances() -> None:
    rng = np.random.default_rng(1)
    base = rng.normal(0.45, 0.01, size=(10, 6))
    variant = rng.normal(0.46, 0.03, size=(16, 6))
    d = welch_difference(base, variant)
    ref = stats.ttest_ind(variant, base, equal_var=False, axis=0)
    assert d.t == pytest.approx(ref.statistic, rel=1e-12, abs=0)
    assert d.p_value == pytest.approx(ref.pvalue, rel=1e-10, abs=0)
    assert d.difference == pytest.approx(variant.mean(axis=0) - base.mean(axis=0), rel=1e-12, abs=0)
    # the half-width is t(0.975, dof) se: the interval excludes 0 exactly when p < 0.05
    assert np.all((np.abs(d.difference) > d.ci95) == (d.p_value < 0.05))


def test_missing_batch_means_are_left_out_per_point() -> None:
    rng = np.random.default_rng(2)
    base = rng.normal(size=(10, 3))
    variant = rng.normal(size=(10, 3))
    variant[[0, 3], 1] = np.nan
    base[1:, 2] = np.nan  # one batch only: no test possible at point 2
    d = welch_difference(base, variant)
    ref = stats.ttest_ind(variant[~np.isnan(variant[:, 1]), 1], base[:, 1], equal_var=False)
    assert d.p_value[1] == pytest.approx(ref.pvalue, rel=1e-10, abs=0)
    assert d.n_variant.tolist() == [10, 8, 10]
    assert np.isnan(d.p_value[2]) and np.isnan(d.ci95[2])


def test_false_alarm_rate_and_coverage_are_the_stated_level() -> None:
    rng = np.random.default_rng(3)
    n_sim = 4000
    base = rng.normal(0.0, 1.0, size=(10, n_sim))
    variant = rng.normal(0.0, 2.0, size=(12, n_sim))
    d = welch_difference(base, variant)
    false_alarms = float(np.mean(d.p_value < 0.05))
    assert 0.040 < false_alarms < 0.060, false_alarms
    coverage = float(np.mean(np.abs(d.difference) <= d.ci95))
    assert 0.940 < coverage < 0.960, coverage


def test_holm_and_benjamini_hochberg_by_hand() -> None:
    p = [0.01, 0.04, 0.03, 0.005, np.nan]
    # Holm: sorted 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1 -> 0.02, 0.03, 0.06, 0.04, running max
    assert holm_adjusted(p)[:4] == pytest.approx([0.03, 0.06, 0.06, 0.02], abs=1e-15)
    # BH: sorted times 4/1, 4/2, 4/3, 4/4 -> 0.02, 0.02, 0.04, 0.04, running min from the top
    assert benjamini_hochberg_adjusted(p)[:4] == pytest.approx([0.02, 0.04, 0.04, 0.02], abs=1e-15)
    assert np.isnan(holm_adjusted(p)[4]) and np.isnan(benjamini_hochberg_adjusted(p)[4])


def test_holm_keeps_the_family_wise_rate_over_a_campaign_of_points() -> None:
    rng = np.random.default_rng(4)
    n_campaigns, n_points = 1000, 40
    any_flag = 0
    for _ in range(n_campaigns):
        d = welch_difference(rng.normal(size=(10, n_points)), rng.normal(size=(10, n_points)))
        any_flag += bool(np.any(holm_adjusted(d.p_value) < 0.05))
    rate = any_flag / n_campaigns
    assert rate < 0.065, rate  # <= 0.05 in theory; 3 binomial sd of slack


@pytest.mark.parametrize("alpha", [0.05, 0.05 / 40])
def test_minimum_detectable_difference_has_the_stated_power(alpha: float) -> None:
    rng = np.random.default_rng(5)
    sigma, n, n_sim = 0.02, 10, 4000
    se_true = sigma * np.sqrt(2.0 / n)
    mdd = float(minimum_detectable_difference(se_true, 2 * n - 2, alpha=alpha))
    # the normal approximation (z_a/2 + z_power) se is a lower bound at finite dof
    z = stats.norm.ppf(1 - alpha / 2) + stats.norm.ppf(0.8)
    assert mdd > z * se_true
    d = welch_difference(rng.normal(0.0, sigma, (n, n_sim)), rng.normal(mdd, sigma, (n, n_sim)))
    power = float(np.mean(d.p_value < alpha))
    assert 0.77 < power < 0.83, power


def test_minimum_detectable_difference_is_nan_without_a_standard_error() -> None:
    out = minimum_detectable_difference([np.nan, 0.0, 0.01], [10.0, 10.0, np.nan])
    assert np.all(np.isnan(out))
