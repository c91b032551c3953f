"""A 95 % band for the time curve of one run (averaging method "curve", contracts/RESULTS.md).

A time curve (Patil's mean particle temperature while the bed cools) is not stationary, so
NOBM's CI of one constant level does not apply; its batches still do. The averaging window
is split into the B batches of the protocol and each batch's mean y_b is a point of the
curve. The batch means scatter about the curve's smooth course with one variance
sigma_b^2 (batches independent, as NOBM assumes); that variance is estimated from the
third-order differences of the batch means, which remove any quadratic trend (the
difference-based estimators of Gasser, Sroka & Jennen-Steinmetz 1986, Biometrika 73:625,
and Hall, Kay & Titterington 1990, Biometrika 77:521, here of order 3):

    d_j = (y_j - 3 y_{j+1} + 3 y_{j+2} - y_{j+3}) / sqrt(20),   j = 0 .. B - 4,
    s_b^2 = mean(d_j^2),   half-width c = t(0.975, nu) s_b,

nu the Satterthwaite degrees of freedom of s_b^2, (tr A)^2 / tr(A^2) with
s_b^2 = y^T A y (the d_j overlap, so nu < B - 3). Every batch mean carries c. A curvature
left by the cubic part of the trend makes c larger, never smaller; so does a stray batch
mean, which enters s_b too: on synthetic cooling curves the band holds the true batch mean
97-98 % of the time (tests/test_curve_band.py), a conservative 95 % interval. The band is the
uncertainty of this run's curve from its own fluctuations, not the spread between runs
from other initial packings: that needs replicates (averaging method "replicates").

Pure functions; missing samples are nan and excluded.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import stats

from postproc.nobm import CONFIDENCE, AveragingProtocol, batch_index, batch_statistic

FloatArray = NDArray[np.float64]

DIFFERENCE = np.array([1.0, -3.0, 3.0, -1.0]) / np.sqrt(20.0)  # unit norm: E d^2 = sigma_b^2
MIN_BATCHES = len(DIFFERENCE) + 1  # two differences at least, else nothing to average

METHOD = (
    "batch means y_b of the averaging window's B batches (the protocol's), at the mean time of their samples; their scatter about the "
    "curve's smooth course from third-order differences d_j = (y_j - 3y_{j+1} + 3y_{j+2} - y_{j+3})/sqrt(20) "
    "(quadratic trends removed; Gasser et al. 1986, Hall et al. 1990), s_b^2 = mean(d_j^2); half-width "
    "t(0.975, nu) s_b for every batch mean, nu the Satterthwaite degrees of freedom of s_b^2; "
    f"no band with fewer than {MIN_BATCHES} batches with data. Sampling uncertainty of this run's curve "
    "(batches independent, as NOBM), not the run-to-run spread (that needs replicates)"
)


@dataclass(frozen=True)
class CurveBand:
    """The batch means of a curve and their common 95 % half-width."""

    t_mid: FloatArray  # mean sample time of each batch (s, simulated time; the nominal middle when empty)
    batch_means: FloatArray  # nan for a batch without data
    samples_per_batch: list[int]
    ci95: float | None  # None with too few batches
    batch_std: float | None  # s_b
    degrees_of_freedom: float | None

    def diagnostics(self) -> dict[str, object]:
        return {"samples_per_batch": self.samples_per_batch, "batch_std": self.batch_std,
                "degrees_of_freedom": self.degrees_of_freedom}


def difference_variance(batch_means: FloatArray) -> tuple[float | None, float | None]:
    """(s_b, nu): the batch means' scatter about a quadratic trend and its degrees of freedom.

    s_b^2 = y^T A y with A = D^T D / m (D the m x B third-difference matrix), so that for
    independent batch means of variance sigma^2, E s_b^2 = sigma^2 tr(A) = sigma^2 and
    Var s_b^2 = 2 sigma^4 tr(A^2): Satterthwaite's nu = 2 (E s^2)^2 / Var s^2 = (tr A)^2 / tr(A^2).
    """
    y = np.asarray(batch_means, dtype=float)
    y = y[np.isfinite(y)]
    m = len(y) - len(DIFFERENCE) + 1
    if len(y) < MIN_BATCHES:
        return None, None
    D = np.zeros((m, len(y)))
    for j in range(m):
        D[j, j:j + len(DIFFERENCE)] = DIFFERENCE
    d = D @ y
    A = D.T @ D / m
    nu = float(np.trace(A) ** 2 / np.trace(A @ A))
    return float(np.sqrt(np.mean(d**2))), nu


def curve_band(time: FloatArray, values: FloatArray, protocol: AveragingProtocol) -> CurveBand:
    """Batch means of a curve over the protocol's window and their common 95 % half-width.

    A batch without data is left out of the differences (its neighbours are then treated as
    adjacent: a rough estimate, said by samples_per_batch)."""
    time = np.asarray(time, dtype=float)
    values = np.asarray(values, dtype=float)
    index = batch_index(time, protocol)
    means, counts = batch_statistic(values, index, protocol.n_batches)
    # A batch mean is the curve's value at the mean time of its samples (exactly, for a linear
    # course), not at the batch's nominal middle: 0, 0.05, ..., 0.75 s average to 0.375 s.
    sample_times = np.where(np.isfinite(values), time, np.nan)
    nominal = protocol.discard + (np.arange(protocol.n_batches) + 0.5) * protocol.batch_length
    t_mean, _ = batch_statistic(sample_times, index, protocol.n_batches)
    t_mid = np.where(np.isfinite(t_mean), t_mean, nominal)
    s_b, nu = difference_variance(means)
    ci95 = None if s_b is None or nu is None else float(stats.t.ppf(0.5 + CONFIDENCE / 2.0, nu)) * s_b
    return CurveBand(t_mid, means, [int(c) for c in counts], ci95, s_b, nu)


def band_warnings(band: CurveBand) -> list[str]:
    """Too few batches for a band; batches without data."""
    out = []
    if band.ci95 is None:
        out.append(f"no band: {int(np.isfinite(band.batch_means).sum())} batches with data, "
                   f"the differences need at least {MIN_BATCHES}")
    empty = [i for i, n in enumerate(band.samples_per_batch) if n == 0]
    if empty:
        out.append(f"batches without data: {empty}")
    return out
