"""Statistics over replicate runs (Goldschmidt seeds): per time, mean and t-based 95 % CI.

Report chapter 5: "The mean and the 95 %-confidence interval of the five replicates is
reported at each time". With n replicates the half-width is t(0.975, n-1) s / sqrt(n),
s the sample standard deviation over replicates at that time.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import stats

FloatArray = NDArray[np.float64]

CONFIDENCE = 0.95
# Sample times of replicates agree to this (s) when they are the same output time.
TIME_MATCH_TOL = 1e-6


@dataclass(frozen=True)
class ReplicateCurve:
    t: FloatArray
    mean: FloatArray
    ci95: FloatArray  # nan where fewer than 2 replicates have a value
    n_replicates: NDArray[np.int64]  # replicates with a value at each time


def mean_and_ci_over_replicates(values: ArrayLike, confidence: float = CONFIDENCE) -> tuple[FloatArray, FloatArray, NDArray[np.int64]]:
    """values (n_replicates, n_times) -> per time (mean, t half-width, n); nan entries are left out."""
    x = np.asarray(values, dtype=float)
    valid = ~np.isnan(x)
    n = valid.sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(valid, x, 0.0).sum(axis=0) / n
        s = np.sqrt(np.where(valid, (x - mean) ** 2, 0.0).sum(axis=0) / (n - 1))
        t_coef = stats.t.ppf(0.5 + confidence / 2.0, np.maximum(n - 1, 1))
        half = np.where(n >= 2, t_coef * s / np.sqrt(n), np.nan)
    return np.where(n >= 1, mean, np.nan), half, n


def common_times(series_times: list[ArrayLike], tol: float = TIME_MATCH_TOL) -> FloatArray:
    """Sample times present in every replicate (within tol), sorted."""
    if not series_times:
        return np.empty(0)
    common = np.asarray(series_times[0], dtype=float)
    for t in series_times[1:]:
        t = np.sort(np.asarray(t, dtype=float))
        if t.size == 0:
            return np.empty(0)
        pos = np.clip(np.searchsorted(t, common), 1, max(t.size - 1, 1))
        nearest = np.minimum(np.abs(t[pos - 1] - common), np.abs(t[np.minimum(pos, t.size - 1)] - common))
        common = common[nearest <= tol]
    return np.sort(common)


def replicate_curve(series: list[tuple[ArrayLike, ArrayLike]], tol: float = TIME_MATCH_TOL) -> ReplicateCurve:
    """Mean and CI over replicate time series [(t, value), ...] at the times all of them share."""
    if not series:
        raise ValueError("no replicate series")
    t_common = common_times([t for t, _ in series], tol)
    rows = []
    for t, v in series:
        t = np.asarray(t, dtype=float)
        v = np.asarray(v, dtype=float)
        order = np.argsort(t)
        t, v = t[order], v[order]
        pos = np.clip(np.searchsorted(t, t_common - tol), 0, max(t.size - 1, 0))
        rows.append(v[pos] if t.size else np.full(t_common.shape, np.nan))
    mean, half, n = mean_and_ci_over_replicates(np.vstack(rows) if rows else np.empty((0, 0)))
    return ReplicateCurve(t=t_common, mean=mean, ci95=half, n_replicates=n)
