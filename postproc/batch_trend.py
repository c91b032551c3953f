"""Does a run's sequence of batch means drift? A least-squares slope test per point.

NOBM (postproc/nobm.py) takes the batch means of the averaging window as independent
draws of one stationary mean. A start-up transient left inside the window (a bed still
expanding after the inlet ramp, a segregation still developing) breaks that premise: the
batch means climb or fall in order, and a mean difference tested on them (Welch,
postproc/mean_difference.py) measures where the transient happened to be, not a change
of the model.

The test: regress the B batch means y_k on their batch number k = 0 .. B-1 by ordinary
least squares; under "no trend" (independent batch means of equal variance) the slope
b = S_ky / S_kk over its standard error sqrt(SSE / ((B - 2) S_kk)) is Student-t with
B - 2 degrees of freedom (e.g. Draper & Smith 1998, Applied Regression Analysis, 3rd
ed., sec. 3.1). Unlike the von Neumann ratio / Young's C (postproc/nobm.py), which
answers "are neighbouring batches alike" and so also fires on short-range correlation,
the slope test answers the start-up question directly: is there a monotone drift across
the window.

Pure and vectorised over points (trailing axis); a missing batch (nan) is left out of
its point, which keeps the batch numbers of the others (their place in time).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import stats

FloatArray = NDArray[np.float64]

# Fewest batch means a slope test needs (B - 2 >= 1 degrees of freedom).
MIN_BATCHES_FOR_TREND = 3


@dataclass(frozen=True)
class BatchTrend:
    """Per point: the slope per batch, its t, degrees of freedom and two-sided p."""

    slope_per_batch: FloatArray
    t: FloatArray
    dof: NDArray[np.int64]
    p_value: FloatArray


def batch_trend(batch_means: ArrayLike) -> BatchTrend:
    """Slope test of batch means (n_batches, n_points), or (n_batches,) for one point.

    nan statistics where fewer than MIN_BATCHES_FOR_TREND batch means are present or all
    are equal (no trend can be tested, and none is claimed). A sequence that lies exactly
    on a sloped line has p = 0.
    """
    y = np.asarray(batch_means, dtype=float)
    y = y[:, None] if y.ndim == 1 else y
    k = np.arange(y.shape[0], dtype=float)[:, None] * np.ones_like(y)
    valid = np.isfinite(y)
    n = valid.sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        k_mean = np.where(valid, k, 0.0).sum(axis=0) / n
        y_mean = np.where(valid, y, 0.0).sum(axis=0) / n
        dk = np.where(valid, k - k_mean, 0.0)
        dy = np.where(valid, y - y_mean, 0.0)
        s_kk = (dk**2).sum(axis=0)
        s_ky = (dk * dy).sum(axis=0)
        s_yy = (dy**2).sum(axis=0)
        slope = s_ky / s_kk
        sse = np.maximum(s_yy - slope * s_ky, 0.0)
        dof = n - 2
        se = np.sqrt(sse / (np.maximum(dof, 1) * s_kk))
        ok = (n >= MIN_BATCHES_FOR_TREND) & (s_yy > 0)
        t = np.where(ok, np.where(se > 0, slope / se, np.inf * np.sign(slope)), np.nan)
    p = np.where(ok, 2.0 * stats.t.sf(np.abs(np.where(ok, t, 0.0)), np.maximum(dof, 1)), np.nan)
    return BatchTrend(
        slope_per_batch=np.where(ok, slope, np.nan),
        t=np.asarray(t, dtype=float),
        dof=np.asarray(dof, dtype=np.int64),
        p_value=np.asarray(p, dtype=float),
    )
