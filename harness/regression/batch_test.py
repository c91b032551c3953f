"""The statistical part of the regression: Welch's t on batch means after the inlet ramp,
Holm over the campaign, the trend check and the minimum detectable difference.

Why this test, this family and this start-up rule: harness/regression/comparison.py's
docstring. The statistics themselves are postproc's pure functions
(postproc/mean_difference.py, postproc/batch_trend.py); this module only picks the batch
means out of two results.json quantities and pools the family.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import NDArray

from postproc.batch_trend import MIN_BATCHES_FOR_TREND, batch_trend
from postproc.mean_difference import holm_adjusted, minimum_detectable_difference, welch_difference

FAMILY_WISE_ALPHA = 0.05  # probability that an unchanged tree flags any tested point
POWER = 0.80
# Fewest batches kept after the inlet ramp, on each side, for a test: the trend check
# needs 3 (one residual degree of freedom), and Welch with 2 + 2 has about 2 dof.
MIN_BATCHES_AFTER_RAMP = max(3, MIN_BATCHES_FOR_TREND)
_TIME_EPS = 1e-9

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class ComparisonContext:
    """What the comparison needs from the case specs (harness compare reads them).

    ``inlet_ramp_end``: (case, run_id) -> simulated time (s) at which the run's inlet
    reaches its own velocity (0 for a constant inlet). A run absent from it has an
    unknown ramp: its batches are not screened and its quantities say so.
    ``headline_quantities``: case -> the spec's ``headline_quantities``.
    ``notes``: lines about reading the specs (e.g. a spec that could not be read).
    """

    inlet_ramp_end: Mapping[tuple[str, str], float] = field(default_factory=dict)
    headline_quantities: Mapping[str, Sequence[str]] = field(default_factory=dict)
    notes: Sequence[str] = ()


@dataclass(frozen=True)
class Protocol:
    discard: float
    batch_length: float
    n_batches: int


def protocol_of(quantity: Mapping[str, Any], run: Mapping[str, Any] | None) -> Protocol | None:
    """The averaging protocol of a quantity (its ``inputs``, else the run's ``averaging``)."""
    for source in ((quantity.get("inputs") or {}), ((run or {}).get("averaging") or {})):
        try:
            return Protocol(float(source["discard"]), float(source["batch_length"]), int(source["n_batches"]))
        except (KeyError, TypeError, ValueError):
            continue
    return None


def batch_means_of(quantity: Mapping[str, Any]) -> FloatArray | None:
    """(n_batches, n_points) batch means of a NOBM quantity, nan for an empty batch; None
    when any point lacks them (a results.json written before they were kept)."""
    diagnostics = quantity.get("diagnostics")
    if isinstance(diagnostics, Mapping):
        diagnostics = [diagnostics]
    if not isinstance(diagnostics, list) or not diagnostics:
        return None
    columns = []
    for d in diagnostics:
        means = d.get("batch_means") if isinstance(d, Mapping) else None
        if not isinstance(means, list) or not means:
            return None
        columns.append([np.nan if v is None else float(v) for v in means])
    if len({len(c) for c in columns}) != 1:
        return None
    return np.asarray(columns, dtype=float).T


def first_batch_after(protocol: Protocol, ramp_end: float) -> int:
    """Index of the first batch whose window starts at or after the end of the ramp."""
    k = int(np.ceil((ramp_end - protocol.discard) / protocol.batch_length - _TIME_EPS))
    return max(k, 0)


@dataclass
class Side:
    """One side's batch means after the ramp, or why there are none to test."""

    batches: FloatArray | None
    first_kept: int = 0
    n_kept: int = 0
    refusal: str | None = None  # why there are no batches to test
    protocol: Protocol | None = None
    refused: bool = False  # True: the start-up cannot be excluded (the quantity is not judged)


def screened_side(quantity: Mapping[str, Any], run: Mapping[str, Any] | None, ramp_end: float | None,
                  label: str) -> Side:
    bm = batch_means_of(quantity)
    if bm is None:
        return Side(None, refusal=f"{label} has no batch means")
    protocol = protocol_of(quantity, run)
    first = 0
    if ramp_end is not None and ramp_end > 0:
        if protocol is None:
            return Side(None, refusal=f"{label}: no averaging protocol, the inlet ramp cannot be screened",
                        refused=True)
        first = first_batch_after(protocol, ramp_end)
    kept = bm[first:]
    n_kept = int(kept.shape[0])
    if ramp_end is not None and n_kept < MIN_BATCHES_AFTER_RAMP:
        start = protocol.discard if protocol else float("nan")
        return Side(None, first, n_kept, protocol=protocol, refused=True, refusal=(
            f"{label}'s averaging window starts at {start:g} s, before the inlet ramp ends at {ramp_end:g} s: "
            f"{n_kept} of {bm.shape[0]} batches lie after it (< {MIN_BATCHES_AFTER_RAMP}); not tested "
            "(start the tier's averaging after the ramp, cases/<case>/spec.yaml)"))
    return Side(kept, first, n_kept, protocol=protocol)


@dataclass
class PointTests:
    """The tests of one quantity, filled in two passes (family-wide Holm in between)."""

    difference: FloatArray
    standard_error: FloatArray
    dof: FloatArray
    p_value: FloatArray
    trend_p_campaign: FloatArray
    trend_p_baseline: FloatArray
    p_adjusted: FloatArray | None = None
    trend_adjusted_campaign: FloatArray | None = None
    trend_adjusted_baseline: FloatArray | None = None
    mdd: FloatArray | None = None


def point_tests(base: Side, current: Side) -> PointTests:
    assert base.batches is not None and current.batches is not None
    d = welch_difference(base.batches, current.batches)
    return PointTests(
        difference=d.difference, standard_error=d.standard_error, dof=d.dof, p_value=d.p_value,
        trend_p_campaign=batch_trend(current.batches).p_value,
        trend_p_baseline=batch_trend(base.batches).p_value,
    )


def mdd_for(standard_error: FloatArray, dof: FloatArray, per_point_alpha: float) -> FloatArray:
    """The minimum detectable difference at ``POWER`` of each point.

    The factor MDD / se depends on the dof alone; it is found exactly (non-central t,
    postproc/mean_difference.py) at each distinct dof rounded down to 0.05 (rounding down
    enlarges the MDD by < 0.1 % at the dof of 5-10 batches, and keeps the work to a few
    dozen root finds for a campaign of hundreds of points).
    """
    se = np.asarray(standard_error, dtype=float)
    nu = np.floor(np.asarray(dof, dtype=float) * 20.0) / 20.0
    out = np.full(se.shape, np.nan)
    ok = np.isfinite(se) & np.isfinite(nu) & (se > 0) & (nu > 0)
    if ok.any():
        out[ok] = se[ok] * np.array([_mdd_factor(v, per_point_alpha) for v in nu[ok].tolist()])
    return out


@lru_cache(maxsize=4096)
def _mdd_factor(dof: float, alpha: float) -> float:
    return float(np.ravel(minimum_detectable_difference([1.0], [dof], alpha=alpha, power=POWER))[0])


def apply_family(tests: Sequence[PointTests]) -> tuple[int, float]:
    """Holm over every tested point of the campaign (and over every trend test), the MDD at
    the per-point level Holm implies. Returns (family size m, per-point alpha)."""
    p = np.concatenate([t.p_value for t in tests]) if tests else np.zeros(0)
    m = int(np.isfinite(p).sum())
    per_point_alpha = FAMILY_WISE_ALPHA / max(m, 1)
    adjusted = holm_adjusted(p)
    trends = np.concatenate([np.concatenate([t.trend_p_campaign, t.trend_p_baseline]) for t in tests]) if tests else p
    trend_adjusted = holm_adjusted(trends)
    at = at_trend = 0
    for t in tests:
        n = t.p_value.size
        t.p_adjusted = adjusted[at:at + n]
        t.trend_adjusted_campaign = trend_adjusted[at_trend:at_trend + n]
        t.trend_adjusted_baseline = trend_adjusted[at_trend + n:at_trend + 2 * n]
        t.mdd = mdd_for(t.standard_error, t.dof, per_point_alpha)
        at += n
        at_trend += 2 * n
    return m, per_point_alpha


def summary(values: FloatArray) -> dict[str, float | None]:
    v = np.asarray(values, dtype=float)
    v = v[np.isfinite(v)]
    if v.size == 0:
        return {"median": None, "min": None, "max": None}
    return {"median": float(np.median(v)), "min": float(v.min()), "max": float(v.max())}
