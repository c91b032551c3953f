"""The difference of two time means, each from its own non-overlapping batch means.

Used wherever two runs are set against each other: a study variant against its base
(issue 19) and tonight's campaign against the committed baseline (issue 21).

Welch's t (Welch 1947, Biometrika 34:28) on the batch means of the two runs: the batch
means of one run are taken as independent draws (the NOBM premise, postproc/nobm.py),
and the two runs have their own variances and batch counts, so the pooled-variance t
does not apply. The degrees of freedom are Welch-Satterthwaite's.

Over the many points of a campaign the tests are many: Holm's step-down (Holm 1979,
Scand. J. Statist. 6:65) keeps the family-wise error rate, Benjamini-Hochberg (1995,
JRSS B 57:289) the false-discovery rate.

The minimum detectable difference is the true difference that the two-sided level-alpha
Welch test detects with the stated power, from the non-central t distribution with
non-centrality delta / se at the Welch dof (the usual power calculation for a t test,
e.g. Cohen 1988, ch. 2, with the Welch variance).

Every function is pure and vectorised over points (trailing axis = point); a missing
batch mean is nan and is left out of its point.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import optimize, stats

FloatArray = NDArray[np.float64]

CONFIDENCE = 0.95
POWER = 0.80


@dataclass(frozen=True)
class MeanDifference:
    """Per point: variant − base, its CI half-width, Welch dof, t and two-sided p."""

    difference: FloatArray
    ci95: FloatArray
    standard_error: FloatArray
    dof: FloatArray
    t: FloatArray
    p_value: FloatArray
    n_base: NDArray[np.int64]
    n_variant: NDArray[np.int64]


def _as_batches(batch_means: ArrayLike) -> FloatArray:
    x = np.asarray(batch_means, dtype=float)
    return x[:, None] if x.ndim == 1 else x


def _mean_var_n(x: FloatArray) -> tuple[FloatArray, FloatArray, NDArray[np.int64]]:
    n = np.sum(np.isfinite(x), axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(n > 0, np.nansum(x, axis=0) / np.maximum(n, 1), np.nan)
        dev = np.where(np.isfinite(x), x - mean, 0.0)
        var = np.where(n > 1, np.sum(dev**2, axis=0) / np.maximum(n - 1, 1), np.nan)
    return mean, var, n


def welch_dof(var_a: FloatArray, n_a: ArrayLike, var_b: FloatArray, n_b: ArrayLike) -> FloatArray:
    """Welch-Satterthwaite degrees of freedom of s_a²/n_a + s_b²/n_b."""
    n_a = np.asarray(n_a, dtype=float)
    n_b = np.asarray(n_b, dtype=float)
    qa, qb = var_a / n_a, var_b / n_b
    with np.errstate(invalid="ignore", divide="ignore"):
        return (qa + qb) ** 2 / (qa**2 / (n_a - 1) + qb**2 / (n_b - 1))


def welch_difference(base: ArrayLike, variant: ArrayLike, confidence: float = CONFIDENCE) -> MeanDifference:
    """Welch difference variant − base from two arrays of batch means (n_batches, n_points).

    The batch counts may differ. A point with fewer than 2 batch means on either side, or
    zero variance on both, has nan statistics (no test is possible, not "no difference").
    """
    a, b = _as_batches(base), _as_batches(variant)
    if a.shape[1:] != b.shape[1:]:
        raise ValueError(f"base has {a.shape[1:]} points, variant {b.shape[1:]}")
    mean_a, var_a, n_a = _mean_var_n(a)
    mean_b, var_b, n_b = _mean_var_n(b)
    ok = (n_a > 1) & (n_b > 1) & ((var_a > 0) | (var_b > 0))
    with np.errstate(invalid="ignore", divide="ignore"):
        se = np.where(ok, np.sqrt(var_a / n_a + var_b / n_b), np.nan)
        dof = np.where(ok, welch_dof(var_a, n_a, var_b, n_b), np.nan)
        diff = mean_b - mean_a
        t = np.where(ok, diff / se, np.nan)
    t_crit = stats.t.ppf(0.5 + confidence / 2, np.where(ok, dof, 1.0))
    p = np.where(ok, 2.0 * stats.t.sf(np.abs(np.where(ok, t, 0.0)), np.where(ok, dof, 1.0)), np.nan)
    return MeanDifference(
        difference=np.asarray(diff, dtype=float),
        ci95=np.where(ok, t_crit * se, np.nan),
        standard_error=np.asarray(se, dtype=float),
        dof=np.asarray(dof, dtype=float),
        t=np.asarray(t, dtype=float),
        p_value=np.asarray(p, dtype=float),
        n_base=n_a,
        n_variant=n_b,
    )


def holm_adjusted(p_values: ArrayLike) -> FloatArray:
    """Holm step-down adjusted p-values (family-wise error rate); nan entries stay nan."""
    p = np.asarray(p_values, dtype=float).ravel()
    out = np.full_like(p, np.nan)
    idx = np.flatnonzero(np.isfinite(p))
    m = idx.size
    if m == 0:
        return out.reshape(np.shape(p_values))
    order = idx[np.argsort(p[idx], kind="stable")]
    stepped = (m - np.arange(m)) * p[order]
    out[order] = np.minimum(np.maximum.accumulate(stepped), 1.0)
    return out.reshape(np.shape(p_values))


def benjamini_hochberg_adjusted(p_values: ArrayLike) -> FloatArray:
    """Benjamini-Hochberg adjusted p-values (false-discovery rate); nan entries stay nan."""
    p = np.asarray(p_values, dtype=float).ravel()
    out = np.full_like(p, np.nan)
    idx = np.flatnonzero(np.isfinite(p))
    m = idx.size
    if m == 0:
        return out.reshape(np.shape(p_values))
    order = idx[np.argsort(p[idx], kind="stable")]
    scaled = p[order] * m / np.arange(1, m + 1)
    out[order] = np.minimum(np.minimum.accumulate(scaled[::-1])[::-1], 1.0)
    return out.reshape(np.shape(p_values))


def _power(delta_over_se: float, dof: float, alpha: float) -> float:
    t_crit = stats.t.ppf(1.0 - alpha / 2, dof)
    # The far lower tail is negligible for delta > 0; scipy's nct.cdf returns nan there at
    # small dof and large non-centrality (e.g. dof 1.5, t_crit 385, delta 20).
    lower = stats.nct.cdf(-t_crit, dof, delta_over_se)
    return float(stats.nct.sf(t_crit, dof, delta_over_se) + (lower if np.isfinite(lower) else 0.0))


def minimum_detectable_difference(
    standard_error: ArrayLike, dof: ArrayLike, alpha: float = 1.0 - CONFIDENCE, power: float = POWER
) -> FloatArray:
    """Smallest |true difference| that a two-sided level-``alpha`` Welch test finds with ``power``.

    ``alpha`` is the per-point level actually used: with a family-wise correction over m
    points, pass the level the correction gives (alpha / m for Bonferroni, the bound Holm
    starts from). nan where the standard error or dof is missing; inf where no difference
    up to 1e6 standard errors reaches the power (a dof near 1 at a small alpha).
    """
    se = np.atleast_1d(np.asarray(standard_error, dtype=float))
    nu = np.broadcast_to(np.asarray(dof, dtype=float), se.shape)
    out = np.full(se.shape, np.nan)
    for i, (s, v) in enumerate(zip(se.ravel(), nu.ravel())):
        if not (np.isfinite(s) and np.isfinite(v) and s > 0 and v > 0):
            continue
        # delta/se lies between the normal-approximation value and a few times it.
        z = stats.norm.ppf(1 - alpha / 2) + stats.norm.ppf(power)
        hi = 50.0 * z + 50.0
        while _power(hi, v, alpha) < power and hi < 1e6:  # small dof: the t quantile, not z, sets the scale
            hi *= 4.0
        if _power(hi, v, alpha) < power:
            out.ravel()[i] = np.inf
            continue
        k = optimize.brentq(lambda d: _power(d, v, alpha) - power, 0.5 * z, hi, xtol=1e-10)
        out.ravel()[i] = k * s
    return out.reshape(np.shape(standard_error))
