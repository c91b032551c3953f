"""Non-overlapping batch means (NOBM) with Student-t 95 % confidence intervals.

The report's chapter 2 (NOBM with a Student-t coefficient,
its reference [31]): drop the start-up time, split the rest into B equal batches by
time, take the mean of each batch, and report the mean of the batch means with the
half-width t(0.975, B - 1) s_B / sqrt(B), s_B the sample standard deviation of the
batch means.

Every function here is pure and vectorised over trailing axes: ``values`` has shape
(n_samples, ...) so that one call handles all boxes of a monitor, or thousands of
synthetic series in a test. Missing samples are ``nan`` (a Lagrangian box with no
particle in it) and are excluded, never averaged as zero.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray
from scipy import stats

FloatArray = NDArray[np.float64]

CONFIDENCE = 0.95
# Fewer batches than this make the t interval wide and the variance estimate itself
# unreliable (contracts/RESULTS.md: a warning below 10).
MIN_BATCHES = 10
# One-sided level of the batch-independence test below.
INDEPENDENCE_TEST_ALPHA = 0.05
# A batch with fewer valid samples than this share of the nominal count is flagged.
SPARSE_BATCH_SHARE = 0.5
# Guards floor((t - discard) / batch_length) against round-off in written sample times.
_TIME_EPS = 1e-9

CORRELATION_CRITERION = (
    "Young's C = 1 - VN/2 (VN the von Neumann ratio of the batch means) exceeds "
    "z(0.95) sqrt((B-2)/(B^2-1)): one-sided 5 % test of independent batch means "
    "(von Neumann 1941, Ann. Math. Stat. 12:367; Young 1941, Ann. Math. Stat. 12:293; "
    "used for batch sizes by Fishman 1978, Manage. Sci. 24:510)"
)

CORRELATION_CRITERION_SHORT = "young_c > z(0.95) sqrt((B-2)/(B^2-1)) (Young 1941 test on the batch means)"


@dataclass(frozen=True)
class AveragingProtocol:
    """The run.json "averaging" block: start-up time dropped, batch length, batch count (s)."""

    discard: float
    batch_length: float
    n_batches: int

    def __post_init__(self) -> None:
        if not self.discard >= 0.0:
            raise ValueError(f"averaging.discard must be >= 0, got {self.discard}")
        if not self.batch_length > 0.0:
            raise ValueError(f"averaging.batch_length must be > 0, got {self.batch_length}")
        if self.n_batches < 1:
            raise ValueError(f"averaging.n_batches must be >= 1, got {self.n_batches}")


@dataclass(frozen=True)
class NobmEstimate:
    """NOBM mean, CI half-width and diagnostics of one scalar series (one profile point)."""

    mean: float
    ci95: float
    batch_means: list[float]
    n_batches: int  # batches with at least one valid sample (those that enter the CI)
    batch_length: float
    samples_per_batch: list[int]  # valid samples per batch
    nominal_samples_per_batch: float | None
    n_samples: int  # valid samples inside the averaging window
    n_excluded_empty: int  # nan samples inside the window (no particle in the region)
    empty_batches: list[int]  # indices of batches with no valid sample
    lag1_autocorrelation: float
    von_neumann_ratio: float
    young_c: float
    batches_correlated: bool
    warnings: list[str] = field(default_factory=list)

    def diagnostics(self) -> dict[str, object]:
        """The results.json diagnostics block (see contracts/RESULTS.md)."""
        return {
            "n_batches": self.n_batches,
            "batch_length": self.batch_length,
            "samples_per_batch": self.samples_per_batch,
            "nominal_samples_per_batch": self.nominal_samples_per_batch,
            "n_samples": self.n_samples,
            "n_excluded_empty": self.n_excluded_empty,
            "empty_batches": self.empty_batches,
            "batch_means": self.batch_means,
            "lag1_autocorrelation": self.lag1_autocorrelation,
            "von_neumann_ratio": self.von_neumann_ratio,
            "young_c": self.young_c,
            "batches_correlated": self.batches_correlated,
            "correlation_criterion": CORRELATION_CRITERION_SHORT,
            "warnings": list(self.warnings),
        }


def batch_index(time: FloatArray, protocol: AveragingProtocol) -> NDArray[np.int64]:
    """Batch number of each sample time, -1 for samples outside the averaging window.

    Batch k holds discard + k L <= t < discard + (k + 1) L, k = 0 .. B - 1.
    """
    time = np.asarray(time, dtype=float)
    k = np.floor((time - protocol.discard) / protocol.batch_length + _TIME_EPS).astype(np.int64)
    return np.where((k >= 0) & (k < protocol.n_batches), k, -1)


def batch_statistic(
    values: FloatArray,
    index: NDArray[np.int64],
    n_batches: int,
    statistic: str = "mean",
    weights: FloatArray | None = None,
) -> tuple[FloatArray, NDArray[np.int64]]:
    """Per-batch mean (or standard deviation) over the valid samples of each batch.

    Returns (stat, count): arrays of shape (n_batches, ...) with the statistic (nan where
    a batch has no valid sample; for "std", also where it has a single one) and the
    number of valid samples per batch. ``weights`` (same shape as values) turns "mean"
    into sum(w v) / sum(w), e.g. weighting each sample by the particle count in the box.
    """
    values = np.asarray(values, dtype=float)
    if values.shape[0] != index.shape[0]:
        raise ValueError(f"{values.shape[0]} samples but {index.shape[0]} sample times")
    if weights is not None and statistic != "mean":
        raise ValueError("weights apply to the batch mean only")
    w_all = None if weights is None else np.asarray(weights, dtype=float).reshape(values.shape)
    shape = (n_batches,) + values.shape[1:]
    stat = np.full(shape, np.nan)
    count = np.zeros(shape, dtype=np.int64)
    for k in range(n_batches):
        block = values[index == k]
        valid = ~np.isnan(block)
        if w_all is not None:
            valid &= w_all[index == k] > 0
        n = valid.sum(axis=0)
        count[k] = n
        w = np.ones_like(block) if w_all is None else np.where(valid, w_all[index == k], 0.0)
        total = np.where(valid, w * block, 0.0).sum(axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            mean = total / np.where(valid, w, 0.0).sum(axis=0)
            if statistic == "mean":
                stat[k] = np.where(n > 0, mean, np.nan)
            elif statistic == "std":
                dev2 = np.where(valid, (block - mean) ** 2, 0.0).sum(axis=0)
                stat[k] = np.where(n > 1, np.sqrt(dev2 / (n - 1)), np.nan)
            else:
                raise ValueError(f"unknown batch statistic {statistic!r} (mean, std)")
    return stat, count


def mean_and_half_width(
    batch_values: FloatArray, confidence: float = CONFIDENCE
) -> tuple[FloatArray, FloatArray, NDArray[np.int64]]:
    """Mean of the batch values and the Student-t half-width t(1-a/2, B-1) s_B / sqrt(B).

    Batches that are nan (no valid sample) are left out, so B is the number of valid
    batches per series. Returns (mean, half_width, B); half_width is nan where B < 2.
    """
    x = np.asarray(batch_values, dtype=float)
    valid = ~np.isnan(x)
    b = valid.sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean = np.where(valid, x, 0.0).sum(axis=0) / b
        dev2 = np.where(valid, (x - mean) ** 2, 0.0).sum(axis=0)
        s_b = np.sqrt(dev2 / (b - 1))
        t_coef = stats.t.ppf(0.5 + confidence / 2.0, np.maximum(b - 1, 1))
        half = np.where(b >= 2, t_coef * s_b / np.sqrt(b), np.nan)
    return np.where(b >= 1, mean, np.nan), half, b


def _compact(x: FloatArray) -> list[FloatArray]:
    """Valid (non-nan) batch values of each series, keeping their order in time."""
    flat = x.reshape(x.shape[0], -1)
    return [flat[~np.isnan(flat[:, j]), j] for j in range(flat.shape[1])]


def lag1_autocorrelation(batch_values: FloatArray) -> FloatArray:
    """r1 = sum (x_i - xbar)(x_{i+1} - xbar) / sum (x_i - xbar)^2 along axis 0.

    Empty batches are skipped (their neighbours are treated as adjacent). nan where
    fewer than 3 valid batches or the batch values are all equal.
    """
    x = np.asarray(batch_values, dtype=float)
    out = np.full(x.shape[1:], np.nan).reshape(-1)
    if not np.isnan(x).any():
        d = x - x.mean(axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            r = (d[1:] * d[:-1]).sum(axis=0) / (d**2).sum(axis=0)
        r = np.where(x.shape[0] >= 3, r, np.nan)
        return np.asarray(r, dtype=float)
    for j, v in enumerate(_compact(x)):
        out[j] = lag1_autocorrelation(v[:, None])[0] if v.size >= 3 else np.nan
    return out.reshape(x.shape[1:])


def von_neumann_ratio(batch_values: FloatArray) -> FloatArray:
    """VN = sum (x_{i+1} - x_i)^2 / sum (x_i - xbar)^2 along axis 0 (von Neumann 1941).

    About 2 for independent batch means, well below 2 for positively correlated ones.
    Empty batches are skipped; nan where fewer than 3 valid batches.
    """
    x = np.asarray(batch_values, dtype=float)
    if not np.isnan(x).any():
        d = x - x.mean(axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            vn = (np.diff(x, axis=0) ** 2).sum(axis=0) / (d**2).sum(axis=0)
        return np.asarray(np.where(x.shape[0] >= 3, vn, np.nan), dtype=float)
    out = np.full(x.shape[1:], np.nan).reshape(-1)
    for j, v in enumerate(_compact(x)):
        out[j] = von_neumann_ratio(v[:, None])[0] if v.size >= 3 else np.nan
    return out.reshape(x.shape[1:])


def batches_look_correlated(
    von_neumann: FloatArray, n_batches: NDArray[np.int64] | int, alpha: float = INDEPENDENCE_TEST_ALPHA
) -> tuple[NDArray[np.bool_], FloatArray]:
    """Young's C test of independent batch means (criterion: CORRELATION_CRITERION).

    C = 1 - VN/2 has mean 0 and variance (B-2)/(B^2-1) for independent normal batch
    means (Young 1941); the batches look correlated when C exceeds its one-sided
    (1 - alpha) normal quantile. Returns (flag, C); never flags with B < 3.
    """
    vn = np.asarray(von_neumann, dtype=float)
    b = np.asarray(n_batches, dtype=float)
    c = 1.0 - vn / 2.0
    with np.errstate(invalid="ignore", divide="ignore"):
        se = np.sqrt((b - 2.0) / (b**2 - 1.0))
        flag = (b >= 3) & (c > stats.norm.ppf(1.0 - alpha) * se)
    return np.asarray(flag, dtype=bool), c


def nobm(
    time: FloatArray,
    values: FloatArray,
    protocol: AveragingProtocol,
    sample_interval: float | None = None,
    statistic: str = "mean",
    weights: FloatArray | None = None,
) -> list[NobmEstimate]:
    """NOBM estimate with diagnostics for every column of ``values`` (n_samples, n_series).

    ``statistic`` "mean" gives the time mean; "std" the mean of the within-batch standard
    deviations (the fluctuating part of the signal), with its own batch-to-batch CI.
    ``sample_interval`` (the monitor's interval, s) gives the nominal samples per batch.
    ``weights`` (n_samples, n_series) weight each sample in its batch mean; a sample with
    zero weight counts as missing.
    """
    time = np.asarray(time, dtype=float)
    values = np.asarray(values, dtype=float)
    if values.ndim == 1:
        values = values[:, None]
    idx = batch_index(time, protocol)
    in_window = idx >= 0
    if weights is not None:
        weights = np.asarray(weights, dtype=float).reshape(values.shape)
        values = np.where(weights > 0, values, np.nan)
    batch_vals, count = batch_statistic(values, idx, protocol.n_batches, statistic, weights)
    mean, half, b_valid = mean_and_half_width(batch_vals)
    r1 = lag1_autocorrelation(batch_vals)
    vn = von_neumann_ratio(batch_vals)
    flag, young_c = batches_look_correlated(vn, b_valid)
    nominal = protocol.batch_length / sample_interval if sample_interval else None
    n_excluded = np.isnan(values[in_window]).sum(axis=0)

    out: list[NobmEstimate] = []
    for j in range(values.shape[1]):
        samples = [int(c) for c in count[:, j]]
        empty = [k for k, n in enumerate(samples) if n == 0]
        warns: list[str] = []
        nb = int(b_valid[j])
        if nb < MIN_BATCHES:
            warns.append(f"only {nb} batches with data (< {MIN_BATCHES}): the CI is wide and its own estimate uncertain")
        if nb < 2:
            warns.append("fewer than 2 batches with data: no confidence interval")
        if empty:
            warns.append(f"batches {empty} have no valid sample (empty region or run shorter than the protocol)")
        if nominal:
            sparse = [k for k, n in enumerate(samples) if 0 < n < SPARSE_BATCH_SHARE * nominal]
            if sparse:
                warns.append(f"batches {sparse} hold fewer than {SPARSE_BATCH_SHARE:.0%} of the nominal {nominal:g} samples")
        if bool(flag[j]):
            warns.append(
                f"batch means look correlated (von Neumann ratio {vn[j]:.2f}, lag-1 autocorrelation "
                f"{r1[j]:.2f}): batches may be shorter than the correlation time, the CI is too narrow"
            )
        out.append(
            NobmEstimate(
                mean=float(mean[j]),
                ci95=float(half[j]),
                batch_means=[float(v) for v in batch_vals[:, j]],
                n_batches=nb,
                batch_length=protocol.batch_length,
                samples_per_batch=samples,
                nominal_samples_per_batch=nominal,
                n_samples=int(sum(samples)),
                n_excluded_empty=int(n_excluded[j]),
                empty_batches=empty,
                lag1_autocorrelation=float(r1[j]),
                von_neumann_ratio=float(vn[j]),
                young_c=float(young_c[j]),
                batches_correlated=bool(flag[j]),
                warnings=warns,
            )
        )
    return out
