"""Statistics of postproc: NOBM intervals and diagnostics, replicates, segregation index."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import signal, stats

from harness.spec.particle_physics import lattice_points, stacked_axis
from postproc.nobm import AveragingProtocol, batch_index, mean_and_half_width, nobm
from postproc.replicates import mean_and_ci_over_replicates, replicate_curve
from postproc.segregation import (
    max_segregation_ratio,
    mean_heights_by_type,
    segregation_index,
    small_mass_fraction,
)

DT = 0.01  # s, 100 Hz as the Muller monitors


def ar1_series(phi: float, n_samples: int, n_series: int, mean: float, rng: np.random.Generator) -> np.ndarray:
    """Stationary AR(1) x_t = mean + phi (x_{t-1} - mean) + e_t, unit innovations, (n_samples, n_series)."""
    e = rng.standard_normal((n_samples, n_series))
    e[0] /= np.sqrt(1.0 - phi**2)  # start in the stationary distribution
    return mean + signal.lfilter([1.0], [1.0, -phi], e, axis=0)


def test_nobm_interval_covers_true_mean_of_ar1_at_nominal_rate() -> None:
    # phi = 0.9: integrated correlation time (1 + phi)/(1 - phi) = 19 samples; batches of
    # 500 samples are 26 times longer, so the batch means are close to independent.
    rng = np.random.default_rng(20240601)
    protocol = AveragingProtocol(discard=1.0, batch_length=5.0, n_batches=10)
    n = int(round((protocol.discard + protocol.n_batches * protocol.batch_length) / DT))
    x = ar1_series(0.9, n, 2000, mean=3.0, rng=rng)
    t = np.arange(n) * DT
    estimates = nobm(t, x, protocol, sample_interval=DT)
    assert all(e.n_batches == 10 and e.samples_per_batch == [500] * 10 for e in estimates)
    covered = np.array([abs(e.mean - 3.0) <= e.ci95 for e in estimates])
    assert 0.93 <= covered.mean() <= 0.97, covered.mean()
    # independent-looking batches: the correlation warning fires about as often as its 5 % level
    assert np.mean([e.batches_correlated for e in estimates]) < 0.10


def test_correlated_batches_are_flagged_and_independent_ones_rarely() -> None:
    rng = np.random.default_rng(7)
    protocol = AveragingProtocol(discard=0.0, batch_length=5 * DT, n_batches=20)
    n = 100
    t = np.arange(n) * DT
    # phi = 0.99: correlation time ~200 samples, batches of 5 samples are far shorter.
    slow = nobm(t, ar1_series(0.99, n, 2000, 0.0, rng), protocol, DT)
    white = nobm(t, rng.standard_normal((n, 2000)), protocol, DT)
    slow_rate = np.mean([e.batches_correlated for e in slow])
    white_rate = np.mean([e.batches_correlated for e in white])
    assert slow_rate > 0.8, slow_rate
    assert white_rate < 0.10, white_rate
    assert all(any("look correlated" in w for w in e.warnings) for e in slow if e.batches_correlated)
    assert np.median([e.von_neumann_ratio for e in slow]) < 1.0 < np.median([e.von_neumann_ratio for e in white])
    assert np.median([e.lag1_autocorrelation for e in slow]) > 0.5


def test_half_width_is_student_t_of_batch_means() -> None:
    batch_means = np.array([1.0, 2.0, 4.0, 3.0, 5.0])
    mean, half, b = mean_and_half_width(batch_means[:, None])
    s = np.std(batch_means, ddof=1)
    assert b[0] == 5
    assert mean[0] == pytest.approx(3.0)
    assert half[0] == pytest.approx(stats.t.ppf(0.975, 4) * s / np.sqrt(5))


def test_batches_split_by_time_after_discard() -> None:
    protocol = AveragingProtocol(discard=0.2, batch_length=0.1, n_batches=3)
    t = np.round(np.arange(0, 0.61, 0.05), 10)
    idx = batch_index(t, protocol)
    # 0.0-0.15 discarded; [0.2, 0.3) -> 0; [0.3, 0.4) -> 1; [0.4, 0.5) -> 2; 0.5 and later beyond the window
    assert idx.tolist() == [-1, -1, -1, -1, 0, 0, 1, 1, 2, 2, -1, -1, -1]


def test_few_batches_warn() -> None:
    protocol = AveragingProtocol(discard=0.0, batch_length=1.0, n_batches=4)
    t = np.arange(400) * DT
    (est,) = nobm(t, np.random.default_rng(1).standard_normal(400), protocol, DT)
    assert est.n_batches == 4
    assert any("< 10" in w for w in est.warnings)


def test_empty_region_samples_are_excluded_and_counted() -> None:
    protocol = AveragingProtocol(discard=0.0, batch_length=1.0, n_batches=3)
    t = np.arange(300) * DT
    v = np.where(np.arange(300) < 150, 1.0, 2.0)
    v[::10] = np.nan  # 30 samples without a particle in the box
    empty_batch = v.copy()
    empty_batch[200:] = np.nan  # the third batch has no particle at all
    est, est_gap = nobm(t, np.column_stack([v, empty_batch]), protocol, DT)
    # batch means 1, (50*1 + 50*2)/100 -> 1.5 over the valid samples, 2; a nan averaged as 0 would give 0.9 etc.
    assert est.batch_means == pytest.approx([1.0, 1.5, 2.0])
    assert est.n_excluded_empty == 30
    assert est.samples_per_batch == [90, 90, 90]
    assert est.mean == pytest.approx(1.5)
    assert est_gap.empty_batches == [2]
    assert est_gap.n_batches == 2
    assert est_gap.n_excluded_empty == 30 + 90
    assert est_gap.mean == pytest.approx(1.25)
    assert any("no valid sample" in w for w in est_gap.warnings)


def test_fluctuation_statistic_recovers_standard_deviation() -> None:
    rng = np.random.default_rng(3)
    protocol = AveragingProtocol(discard=0.0, batch_length=10.0, n_batches=10)
    t = np.arange(10000) * DT
    (est,) = nobm(t, 0.3 * rng.standard_normal(10000) - 0.1, protocol, DT, statistic="std")
    assert abs(est.mean - 0.3) <= max(est.ci95, 0.01)
    assert est.ci95 < 0.02


def test_replicate_mean_and_t_interval_per_time() -> None:
    values = np.array([[0.0, 1.0, 2.0], [0.2, 1.4, np.nan], [0.4, 1.2, 2.2]])
    mean, half, n = mean_and_ci_over_replicates(values)
    assert mean == pytest.approx([0.2, 1.2, 2.1])
    assert n.tolist() == [3, 3, 2]
    assert half[0] == pytest.approx(stats.t.ppf(0.975, 2) * 0.2 / np.sqrt(3))
    assert half[2] == pytest.approx(stats.t.ppf(0.975, 1) * np.std([2.0, 2.2], ddof=1) / np.sqrt(2))


def test_replicate_curve_uses_shared_times() -> None:
    curve = replicate_curve([([0.0, 1.0, 2.0], [1.0, 2.0, 3.0]), ([1.0, 2.0, 3.0], [3.0, 4.0, 5.0])])
    assert curve.t.tolist() == [1.0, 2.0]
    assert curve.mean.tolist() == [2.5, 3.5]


def column_lattice(width: float, depth: float, diameter: float, y0: float, n_layers: int) -> np.ndarray:
    """Particle centres (x, y, z) of a simple cubic packing of n_layers layers from height y0."""
    nx, nz = int(round(width / diameter)), int(round(depth / diameter))
    r = diameter / 2
    return lattice_points(stacked_axis(r, diameter, nx), stacked_axis(y0 + r, diameter, n_layers),
                          stacked_axis(r, diameter, nz))


@pytest.mark.parametrize("n_small_layers, n_large_layers", [(10, 18), (50, 6)])
def test_segregation_index_is_one_for_small_layer_over_large_layer(n_small_layers: int, n_large_layers: int) -> None:
    d_small, d_large, rho = 1.5e-3, 2.5e-3, 2525.0  # Goldschmidt glass beads (report table 3)
    width = depth = 15e-3  # a whole number of both diameters
    large = column_lattice(width, depth, d_large, 0.0, n_large_layers)
    small = column_lattice(width, depth, d_small, n_large_layers * d_large, n_small_layers)
    y = np.concatenate([small[:, 1], large[:, 1]])
    types = np.array([1] * len(small) + [2] * len(large))
    x1 = small_mass_fraction({1: len(small), 2: len(large)}, {1: d_small, 2: d_large}, {1: rho, 2: rho}, 1)
    heights = mean_heights_by_type(y, types)
    assert float(segregation_index(heights[1], heights[2], x1)) == pytest.approx(1.0, abs=1e-12)
    # and the reversed arrangement (large over small) is "negative" segregation
    large_top = column_lattice(width, depth, d_large, n_small_layers * d_small, n_large_layers)
    small_bottom = column_lattice(width, depth, d_small, 0.0, n_small_layers)
    rev = mean_heights_by_type(np.concatenate([small_bottom[:, 1], large_top[:, 1]]), types)
    assert float(segregation_index(rev[1], rev[2], x1)) < 0.0


def test_segregation_index_is_zero_for_well_mixed_bed() -> None:
    # Well mixed: both sizes seeded uniformly over the same bed height (X_1 = 0.25 counts of eqs. 5-6, scaled down).
    rng = np.random.default_rng(11)
    d_small, d_large, h = 1.5e-3, 2.5e-3, 0.15
    n_small, n_large = 29400 // 3, 20000 // 3
    y = np.concatenate([rng.uniform(d_small / 2, h - d_small / 2, n_small), rng.uniform(d_large / 2, h - d_large / 2, n_large)])
    types = np.array([1] * n_small + [2] * n_large)
    x1 = small_mass_fraction({1: n_small, 2: n_large}, {1: d_small, 2: d_large}, {1: 2525.0, 2: 2525.0}, 1)
    assert x1 == pytest.approx(0.25, abs=0.01)
    heights = mean_heights_by_type(y, types)
    # sd of s here ~ 0.6 % (mean heights known to ~0.3 mm over 150 mm, divided by S_max - 1 = 1.33)
    assert abs(float(segregation_index(heights[1], heights[2], x1))) < 0.02


def test_max_segregation_ratio_eq4() -> None:
    assert max_segregation_ratio(0.25) == pytest.approx(1.75 / 0.75)
    assert max_segregation_ratio(0.75) == pytest.approx(5.0)
    with pytest.raises(ValueError):
        max_segregation_ratio(1.0)


def test_visit_weighted_batch_mean() -> None:
    # two samples per batch: 1 particle at 1 m/s and 3 particles at 2 m/s -> (1 + 6)/4; an empty box sample is missing
    protocol = AveragingProtocol(discard=0.0, batch_length=2 * DT, n_batches=2)
    t = np.arange(4) * DT
    v = np.array([1.0, 2.0, 1.0, 5.0])
    n = np.array([1.0, 3.0, 2.0, 0.0])
    (est,) = nobm(t, v, protocol, DT, weights=n)
    assert est.batch_means == pytest.approx([1.75, 1.0])
    assert est.n_excluded_empty == 1 and est.samples_per_batch == [2, 1]
