"""The 95 % band of a single run's time curve (postproc/curve_band.py): its variance
estimate removes a quadratic trend, its degrees of freedom are Satterthwaite's, and it
covers the true batch means of synthetic cooling curves at its nominal level."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.signal import lfilter

from postproc.curve_band import MIN_BATCHES, band_warnings, curve_band, difference_variance
from postproc.nobm import AveragingProtocol

VALIDATION = AveragingProtocol(discard=0.0, batch_length=0.8, n_batches=10)  # Patil validation tier
SAMPLE_INTERVAL = 0.05  # 20 Hz, the Patil monitor


def cooling_curve(t: np.ndarray, tau: float = 40.0) -> np.ndarray:
    """Beads at 90 degC cooled by nitrogen at 20 degC, time constant tau (a smooth stand-in)."""
    return 293.15 + 70.0 * np.exp(-t / tau)


def ar1(rng: np.random.Generator, n: int, phi: float, sigma: float) -> np.ndarray:
    """Stationary AR(1) noise of standard deviation sigma and lag-1 correlation phi."""
    shocks = rng.normal(0.0, sigma * np.sqrt(1.0 - phi**2), n)
    shocks[0] = rng.normal(0.0, sigma)
    return lfilter([1.0], [1.0, -phi], shocks)


def test_a_quadratic_trend_leaves_no_scatter() -> None:
    b = np.arange(10.0)
    s_b, nu = difference_variance(300.0 - 2.0 * b + 0.3 * b**2)
    assert s_b is not None and s_b < 1e-12
    assert nu is not None and 1.0 < nu < 10 - 3


def test_satterthwaite_degrees_of_freedom_match_the_variance_of_the_estimate() -> None:
    """nu = 2 / Var(s_b^2 / sigma^2) for independent unit-variance batch means: the formula
    against 40,000 draws (the Monte Carlo 2/Var has a relative error near 1 %)."""
    rng = np.random.default_rng(7)
    _, nu = difference_variance(np.zeros(10))
    draws = np.array([difference_variance(rng.normal(size=10))[0] ** 2 for _ in range(40_000)])
    assert abs(draws.mean() - 1.0) < 0.02  # unbiased
    assert nu == pytest.approx(2.0 / draws.var(), rel=0.05)


@pytest.mark.parametrize("phi", [0.0, 0.6])
def test_the_band_covers_the_true_batch_means_at_95_percent(phi: float) -> None:
    """2,000 synthetic cooling curves (10 x 0.8 s batches, 20 Hz, AR(1) noise of 0.05 K with
    lag-1 phi per sample, batches nearly independent): the share of batch means whose band
    holds the noise-free batch mean is at least 0.95 - 0.005 (binomial standard error 0.0015
    per 20,000 intervals) and at most 0.985. Measured: 0.976 (phi 0) and 0.967 (phi 0.6),
    conservative because a batch mean that strays also widens s_b, in which it takes part."""
    rng = np.random.default_rng(11)
    t = np.arange(0.0, 8.0 - 1e-9, SAMPLE_INTERVAL)
    truth = cooling_curve(t)
    index = np.floor(t / VALIDATION.batch_length + 1e-9).astype(int)
    true_means = np.array([truth[index == b].mean() for b in range(VALIDATION.n_batches)])
    hits = []
    for _ in range(2000):
        band = curve_band(t, truth + ar1(rng, len(t), phi, 0.05), VALIDATION)
        assert band.ci95 is not None
        hits.append(np.abs(band.batch_means - true_means) <= band.ci95)
    assert 0.945 <= np.mean(hits) <= 0.985


def test_batch_means_and_mid_times_follow_the_protocol() -> None:
    t = np.arange(0.0, 8.0 - 1e-9, SAMPLE_INTERVAL)
    band = curve_band(t, cooling_curve(t), VALIDATION)
    assert np.allclose(band.t_mid, 0.375 + 0.8 * np.arange(10))  # mean time of 0, 0.05, ..., 0.75 s
    assert band.samples_per_batch == [16] * 10
    assert band.batch_means[0] == pytest.approx(cooling_curve(t[:16]).mean(), abs=1e-12)


def test_too_few_batches_give_no_band_and_say_so() -> None:
    t = np.arange(0.02, 0.05 - 1e-9, 0.002)  # the smoke tier: three 0.01 s batches
    band = curve_band(t, cooling_curve(t), AveragingProtocol(discard=0.02, batch_length=0.01, n_batches=3))
    assert band.ci95 is None
    assert any(f"at least {MIN_BATCHES}" in w for w in band_warnings(band))


def test_missing_samples_are_left_out() -> None:
    t = np.arange(0.0, 8.0 - 1e-9, SAMPLE_INTERVAL)
    values = cooling_curve(t)
    values[index_of_first := 20] = np.nan
    band = curve_band(t, values, VALIDATION)
    assert band.samples_per_batch[1] == 15 and index_of_first // 16 == 1
    assert np.isfinite(band.batch_means).all()
