"""Regression of a campaign against a baseline: pure functions of two results.json dicts.

A baseline is a campaign ``results.json`` (contracts/RESULTS.md) that was accepted.
Quantities are matched by (case, run_id, name) and point index. How a point is judged
depends on what both sides carry:

* **Welch's t on the batch means, Holm over the campaign** (every tier but smoke, every
  NOBM point, i.e. profiles and scalars whose ``diagnostics`` keep ``batch_means``). The
  batch means of a run are the NOBM premise's independent draws of its time mean
  (postproc/nobm.py); the two campaigns have their own variances and batch counts, so the
  difference of means is tested with Welch's t and Satterthwaite's degrees of freedom
  (postproc/mean_difference.py). A point is flagged when its Holm-adjusted p-value is at
  most ``FAMILY_WISE_ALPHA`` (Holm 1979, Scand. J. Statist. 6:65; valid under any
  dependence between points).

  *The family* is every point tested this way in the whole campaign: all points of all
  quantities of all runs. The night's verdict is one decision ("did anything change?"),
  and the error a user meets is a red night on an unchanged tree; with the family per
  quantity, each of the nightly's ~80 quantities would get its own 5 %, and an unchanged
  tree would go red on most nights. So ``FAMILY_WISE_ALPHA`` bounds the probability that an
  unchanged tree flags anything at all.

  *Start-up*: a batch whose window starts before the run's inlet ramp ends (the time its
  inlet reaches its own velocity, from the case spec; ``ComparisonContext``) is dropped on
  both sides. With fewer than ``MIN_BATCHES_AFTER_RAMP`` batches left on a side the
  quantity is **refused** (verdict "refused", with the line saying why): the averaging
  window of that tier starts inside the ramp and a test would measure the ramp. The kept
  batch means are checked for a trend (least-squares slope test, postproc/batch_trend.py,
  Holm over the campaign's trend tests at ``FAMILY_WISE_ALPHA``); a trend is reported as a
  warning of the quantity, since it breaks the stationarity the test assumes.

  *Power*: per point, the minimum detectable difference (MDD) is the true difference the
  two-sided Welch test finds with probability ``POWER`` at the per-point level Holm
  implies for one changed point, ``FAMILY_WISE_ALPHA / m`` (m the family size: Holm's
  first step; a single shifted point among unchanged ones is flagged exactly when its p
  is below it). Reported per quantity (median and range over its points) and per
  headline quantity of each case.

* **Tolerance**: on the smoke tier (deterministic: same inputs, binaries and
  decomposition reproduce a 50 ms run, and 3 batches per point are too few for a test
  with any power: at m of a few hundred the MDD is tens of standard errors), and for
  points without a CI on either side (single-run curves), a point is flagged when
  ``|mean - mean_b| > max(abs_tol(quantity), rel_tol(quantity) * |mean_b|)``; also a
  tested point whose batch means have no variance on either side.
* **CI overlap**, only as a stated fallback: a point with a CI but no batch means on one
  side (a baseline written before batch means were kept, replicate means over seeds) is
  flagged when the 95 % CIs no longer overlap, ``|mean - mean_b| > ci95 + ci95_b``; the
  quantity's ``method`` and a line say so, and it is outside the Holm family.

Performance is compared in units of each machine's calibration, never in raw
seconds: every campaign times a fixed workload (Debian's ``liggghts`` and
``icoFoam`` on constant inputs, ``harness/cost/machine_calibration.py``) on each host that runs
it, and results.json carries it (``calibration``, and ``host`` per run). A run's
*calibrated* wall time is ``wall_time_s / calibration_s`` of its host; it is flagged
when it exceeds ``PERFORMANCE_FACTOR`` times the baseline's calibrated wall time.
A machine twice as slow (or twice as loaded) doubles both numbers and passes; a
solver twice as slow on the same machine doubles only the first and fails. When
either side has no calibration for the run's host (a baseline made before
calibrations were recorded, or a workload that changed), performance is "not
compared", with the reason: wall times of two machines are never compared raw.

Why ``PERFORMANCE_FACTOR = 1.75``: the calibration and the runs are not timed at
the same moment, and on a shared 2-core machine the load moves between them. With
both cores hogged (tests/test_calibration.py) the raw wall times of the Müller
smoke runs grew 3-4x and the calibration followed, leaving calibrated ratios of
0.94-1.37 for an unchanged tree. 1.75 stays clear of that noise and still flags a
solver that became twice as slow. It is deliberately looser than a same-machine
limit (e.g. 1.2x): a tight limit on a shared machine only teaches people to
ignore the verdict.

Why short runs are pooled (``MIN_TIMED_WALL_S = 10``): a run of a few seconds is
mostly start-up (mpirun, reading the mesh, the first LIGGGHTS neighbour build), and
its wall time moves by half between identical workloads. The committed smoke
baseline's three Li-Janssen runs (same bed, same steps) took 2.28, 3.20 and 3.33 s,
and an unchanged tree's Y0.6 later took 3.64 s: calibrated x1.77, over the limit.
Its Patil runs (20-24 s, 9 % apart for the same bed) time their work. So a run that
took under 10 s on both sides is not judged alone (verdict ``pooled``, its ratio shown);
all such runs of the campaign are judged together in one ``pooled`` row, the ratio of
their summed calibrated wall times, by the same factor. A solver twice as slow
doubles the sum and fails it; one slow start-up among many does not; a short run that
became 10 s or longer is judged alone.

Everything here is a pure function of the two results dicts (and the spec-derived
``ComparisonContext``), so it is tested on synthetic campaigns without running anything.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from harness.regression.batch_test import (
    FAMILY_WISE_ALPHA,
    MIN_BATCHES_AFTER_RAMP,
    POWER,
    ComparisonContext,
    PointTests,
    apply_family,
    point_tests,
    screened_side,
    summary,
)

PERFORMANCE_FACTOR = 1.75  # calibrated wall time / baseline's; why 1.75: module docstring
MIN_TIMED_WALL_S = 10.0  # a run shorter on both sides is judged in the pooled row; why: module docstring
POOLED_CASE = "(pooled)"  # the case name of the pooled row of short runs


@dataclass(frozen=True)
class Tolerance:
    """Allowed drift of a deterministic quantity: max(absolute, relative * |baseline|)."""

    absolute: float
    relative: float
    why: str

    def allowed(self, baseline_value: float) -> float:
        return max(self.absolute, self.relative * abs(baseline_value))


# Per quantity kind, in the quantity's unit. Chosen a few times above what a
# rebuilt binary or a different MPI reduction order moves a smoke-tier mean
# (round-off grows through the chaotic particle dynamics over the short run), and
# below the spread of the quantity over the smoke runs, so that a changed model can
# show (tests/test_baseline_quantities.py). The yardstick, measured on the smoke tier
# at 98916db, 1 rank against 2 ranks (another decomposition, a larger change than a
# reduction order), max |difference| per kind: void fraction 0.0018, particle velocity
# 0.018 m/s, particle temperature 0.014 K, outlet gas temperature 2e-5 K, segregation
# index 4e-7, mean height 8e-8 m; remeasured at 595c809 (Müller and Link smoke): void
# fraction 0.0018, particle velocity, its std and its visit-weighted mean 0.018 m/s each;
# the smoke spreads: void fraction 0.0102, segregation index 0.0113.
TOLERANCES: dict[str, Tolerance] = {
    "void_fraction": Tolerance(0.005, 0.0, "gas volume fraction, absolute 0.005"),
    "particle_vertical_velocity_std": Tolerance(0.02, 0.05, "m/s: 0.02 absolute or 5 %"),
    "particle_vertical_velocity": Tolerance(0.02, 0.05, "m/s: 0.02 absolute or 5 %"),
    # (the default 2 % was 0.004 m/s at the median, below its own 1-vs-2-rank shift 0.018)
    "particle_vertical_velocity_visit_weighted": Tolerance(0.02, 0.05, "m/s: 0.02 absolute or 5 %"),
    "particle_temperature": Tolerance(0.05, 0.0, "K: 0.05 absolute"),
    # (outlet gas 1 vs 2 ranks: 2e-5 K; the default 2 % was 6 K, above the smoke spread 3.5 K)
    "gas_outlet_temperature": Tolerance(0.05, 0.0, "K: 0.05 absolute"),
    "segregation_index": Tolerance(0.002, 0.0, "dimensionless: 0.002 absolute"),
    "particle_mean_height": Tolerance(0.5e-3, 0.01, "m: 0.5 mm or 1 %"),
}
DEFAULT_TOLERANCE = Tolerance(0.0, 0.02, "any other quantity: 2 % of the baseline value")


def tolerance_for(quantity: str) -> Tolerance:
    return TOLERANCES.get(quantity, DEFAULT_TOLERANCE)


def _as_list(value: Any) -> list[float | None]:
    if value is None:
        return []
    if isinstance(value, (int, float)):
        return [float(value)]
    return [None if v is None else float(v) for v in value]


def _finite(x: float | None) -> bool:
    return x is not None and math.isfinite(x)


def _abscissa(q: dict[str, Any]) -> list[float | None]:
    return _as_list(q.get("x") if q.get("x") is not None else q.get("t"))


def _aligned(current: dict[str, Any], base: dict[str, Any]) -> tuple[list, list, list, list, str | None]:
    """Means and CIs of both sides on the baseline's points.

    Points are matched by index (contracts/RESULTS.md). A curve sampled at other times (a
    resumed run with another write interval) is interpolated to the baseline's
    times inside its range; a profile with another number of points is an error.
    """
    m, c = _as_list(current.get("mean")), _as_list(current.get("ci95"))
    mb, cb = _as_list(base.get("mean")), _as_list(base.get("ci95"))
    c = c if c else [None] * len(m)
    cb = cb if cb else [None] * len(mb)
    if len(m) == len(mb):
        return m, c, mb, cb, None
    xb, x = _abscissa(base), _abscissa(current)
    if current.get("kind") == "curve" and len(x) == len(m) and len(xb) == len(mb) and len(x) > 1:
        xs = np.asarray(x, dtype=float)
        order = np.argsort(xs)
        xs = xs[order]
        ys = np.asarray([np.nan if v is None else v for v in m], dtype=float)[order]
        cs = np.asarray([np.nan if v is None else v for v in c], dtype=float)[order]
        mi, ci = [], []
        for t in xb:
            if t is None or t < xs[0] or t > xs[-1]:
                mi.append(None)
                ci.append(None)
            else:
                mi.append(float(np.interp(t, xs, ys)))
                ci.append(float(np.interp(t, xs, cs)))
        return mi, ci, mb, cb, None
    return [], [], mb, cb, f"{len(m)} points, baseline has {len(mb)}"


def _points_of(q: dict[str, Any]) -> int:
    return len(_as_list(q.get("mean")))


def compare_quantity(
    current: dict[str, Any] | None, base: dict[str, Any], deterministic_tier: bool,
    tests: PointTests | None = None, method: str | None = None, note: str | None = None,
) -> dict[str, Any]:
    """Verdict for one quantity: pass, fail (with reasons), refused or missing.

    Without ``tests`` the points are judged by tolerance (deterministic tier, or no CI on
    either side) or by CI overlap (a CI on both sides; ``method`` "ci-overlap" says it is
    the fallback, ``note`` why). With ``tests`` (Welch on batch means, Holm-adjusted by
    :func:`compare_results`) a point is flagged when its adjusted p is at most
    ``FAMILY_WISE_ALPHA``; a tested point without variance falls back to the tolerance.
    ``method`` "refused" with ``note``: the quantity is not judged (its averaging window
    starts inside the inlet ramp).
    """
    quantity = str(base.get("quantity") or base.get("name"))
    tol = tolerance_for(quantity)
    if method is None:
        has_ci = any(_finite(v) for v in _as_list(base.get("ci95"))) and any(
            _finite(v) for v in _as_list((current or {}).get("ci95")))
        method = "welch-holm" if tests is not None else "ci-overlap" if has_ci and not deterministic_tier else "tolerance"
    out: dict[str, Any] = {
        "name": base.get("name"),
        "kind": base.get("kind"),
        "quantity": quantity,
        "unit": base.get("unit"),
        "method": method,
        "tolerance": {"absolute": tol.absolute, "relative": tol.relative},
        "n_points": _points_of(base),
        "n_flagged": 0,
        "max_abs_difference": None,
        "reasons": [],
        "warnings": [note] if note and method != "refused" else [],
    }
    if current is None:
        out["verdict"] = "fail"
        out["reasons"].append("quantity missing from the campaign")
        return out
    if method == "refused":
        out["verdict"] = "refused"
        out["reasons"].append(note or "not tested")
        return out
    m, c, mb, cb, problem = _aligned(current, base)
    if problem:
        out["verdict"] = "fail"
        out["reasons"].append(problem)
        return out
    flagged_test: list[int] = []
    flagged_ci: list[int] = []
    flagged_tol: list[int] = []
    flagged_missing: list[int] = []
    n_tested = n_by_tolerance = 0
    max_diff = 0.0
    for i, (mi, ci, mbi, cbi) in enumerate(zip(m, c, mb, cb)):
        if not _finite(mbi) and not _finite(mi):
            continue  # both empty (e.g. a box no particle visited): nothing to compare
        if not _finite(mi) or not _finite(mbi):
            flagged_missing.append(i)
            continue
        diff = abs(mi - mbi)
        if tests is not None and tests.p_adjusted is not None and math.isfinite(tests.p_adjusted[i]):
            n_tested += 1
            max_diff = max(max_diff, abs(float(tests.difference[i])))
            if tests.p_adjusted[i] <= FAMILY_WISE_ALPHA:
                flagged_test.append(i)
            continue
        max_diff = max(max_diff, diff)
        has_ci = _finite(ci) and _finite(cbi)
        if tests is None and has_ci and not deterministic_tier and diff > ci + cbi:
            flagged_ci.append(i)
        if deterministic_tier or not has_ci or tests is not None:
            n_by_tolerance += 1
            if diff > tol.allowed(mbi):
                flagged_tol.append(i)
    out["max_abs_difference"] = max_diff
    flagged = sorted(set(flagged_test) | set(flagged_ci) | set(flagged_tol) | set(flagged_missing))
    out["n_flagged"] = len(flagged)
    if flagged_test:
        worst = min(flagged_test, key=lambda i: float(tests.p_adjusted[i]))  # type: ignore[union-attr, index]
        out["reasons"].append(
            f"Welch t on the batch means: Holm-adjusted p <= {FAMILY_WISE_ALPHA:g} at {len(flagged_test)} point(s), "
            f"first index {flagged_test[0]} (smallest adjusted p {float(tests.p_adjusted[worst]):.2g} at "  # type: ignore[union-attr, index]
            f"index {worst}, difference {float(tests.difference[worst]):+.3g})")  # type: ignore[union-attr]
    if flagged_ci:
        out["reasons"].append(f"95% CIs no longer overlap at {len(flagged_ci)} point(s), first index {flagged_ci[0]}")
    if flagged_tol:
        out["reasons"].append(
            f"moved beyond tolerance ({tol.why}) at {len(flagged_tol)} point(s), first index {flagged_tol[0]}"
        )
    if flagged_missing:
        out["reasons"].append(f"value present on one side only at {len(flagged_missing)} point(s)")
    if tests is not None:
        out["n_tested"] = n_tested
        out["n_by_tolerance"] = n_by_tolerance
        if n_by_tolerance:
            out["warnings"].append(
                f"{n_by_tolerance} point(s) without batch-mean variance on both sides (or < 2 batches): "
                "compared by tolerance")
        _add_test_figures(out, tests)
    out["verdict"] = "fail" if flagged else "pass"
    return out


def _add_test_figures(out: dict[str, Any], tests: PointTests) -> None:
    """MDD, adjusted p and the trend check of a tested quantity, into its comparison entry."""
    def listed(values: Any) -> list[float | None]:
        return [float(v) if math.isfinite(v) else None for v in np.asarray(values, dtype=float).tolist()]

    out["mdd"] = summary(tests.mdd) if tests.mdd is not None else summary(np.zeros(0))
    out["mdd_per_point"] = listed(tests.mdd) if tests.mdd is not None else []
    out["p_adjusted"] = listed(tests.p_adjusted) if tests.p_adjusted is not None else []
    out["difference"] = listed(tests.difference)
    for side, adjusted in (("campaign", tests.trend_adjusted_campaign), ("baseline", tests.trend_adjusted_baseline)):
        if adjusted is None:
            continue
        trending = [i for i, p in enumerate(np.asarray(adjusted).tolist()) if math.isfinite(p) and p <= FAMILY_WISE_ALPHA]
        out.setdefault("trend", {})[side] = trending
        if trending:
            out["warnings"].append(
                f"{side} batch means trend at {len(trending)} point(s), first index {trending[0]} (slope test, "
                f"Holm {FAMILY_WISE_ALPHA:g} over the campaign): a start-up transient inside the averaging window; "
                "the test assumes stationary batch means")


def run_calibration(results: dict[str, Any], run: dict[str, Any] | None) -> tuple[float | None, str | None, str]:
    """(calibration_s of the run's host, workload id, reason when there is none).

    A run without a host (results.json of an older campaign) takes the campaign's
    only calibration when there is exactly one.
    """
    calibration = results.get("calibration") or {}
    hosts = calibration.get("hosts") or {}
    if not hosts:
        return None, None, "no calibration recorded"
    host = (run or {}).get("host")
    if host is None and len(hosts) == 1:
        host = next(iter(hosts))
    entry = hosts.get(host)
    seconds = (entry or {}).get("calibration_s")
    if not isinstance(seconds, (int, float)) or seconds <= 0:
        return None, None, f"no calibration for host {host!r}"
    return float(seconds), entry.get("workload"), ""


def compare_performance(
    current: dict[str, Any] | None, base: dict[str, Any],
    calibration: float | None = None, base_calibration: float | None = None,
    not_compared: str | None = None,
) -> dict[str, Any]:
    """Verdict on one run's wall time: ``pass``/``fail`` on the calibrated ratio,
    ``not measured`` (no wall time) or ``not compared`` (no usable calibration)."""
    wall = (current or {}).get("wall_time_s")
    wall_b = base.get("wall_time_s")
    out: dict[str, Any] = {
        "case": base.get("case"),
        "run_id": base.get("run_id"),
        "wall_time_s": wall,
        "baseline_wall_time_s": wall_b,
        "calibration_s": calibration,
        "baseline_calibration_s": base_calibration,
        "ratio": None,
        "limit": PERFORMANCE_FACTOR,
        "reason": None,
    }
    if not isinstance(wall, (int, float)) or not isinstance(wall_b, (int, float)) or wall_b <= 0 or wall <= 0:
        out["verdict"] = "not measured"
        out["reason"] = "no wall time on one side"
        return out
    if not_compared or calibration is None or base_calibration is None:
        out["verdict"] = "not compared"
        out["reason"] = not_compared or "no calibration"
        return out
    out["ratio"] = (wall / calibration) / (wall_b / base_calibration)
    out["verdict"] = "fail" if out["ratio"] > PERFORMANCE_FACTOR else "pass"
    return out


def pool_short_runs(performance: list[dict[str, Any]], min_wall_s: float = MIN_TIMED_WALL_S) -> list[dict[str, Any]]:
    """The runs' performance rows with every judged run that took under ``min_wall_s``
    in the campaign and in the baseline marked ``pooled``, and one more row judging them
    together: the ratio
    of their summed calibrated wall times, sum(wall / calibration) over the sum for the
    baseline, against ``PERFORMANCE_FACTOR``. No short run, no extra row."""
    short = [p for p in performance
             if p["verdict"] in ("pass", "fail") and max(p["wall_time_s"], p["baseline_wall_time_s"]) < min_wall_s]
    if not short:
        return performance
    ids = {id(p) for p in short}
    rows = [{**p, "verdict": "pooled",
             "reason": f"{p['wall_time_s']:.3g} s, baseline {p['baseline_wall_time_s']:.3g} s, both < {min_wall_s:g} s: "
                       f"start-up dominates one run; judged with the other short runs in the {POOLED_CASE} row"}
            if id(p) in ids else p for p in performance]
    calibrated = sum(p["wall_time_s"] / p["calibration_s"] for p in short)
    calibrated_b = sum(p["baseline_wall_time_s"] / p["baseline_calibration_s"] for p in short)
    ratio = calibrated / calibrated_b
    rows.append({
        "case": POOLED_CASE,
        "run_id": f"{len(short)} run(s) under {min_wall_s:g} s",
        "runs": [f"{p['case']}/{p['run_id']}" for p in short],
        "wall_time_s": sum(p["wall_time_s"] for p in short),
        "baseline_wall_time_s": sum(p["baseline_wall_time_s"] for p in short),
        "calibration_s": None,
        "baseline_calibration_s": None,
        "ratio": ratio,
        "limit": PERFORMANCE_FACTOR,
        "reason": "summed calibrated wall times of the short runs",
        "pooled_row": True,
        "verdict": "fail" if ratio > PERFORMANCE_FACTOR else "pass",
    })
    return rows


def _performance(current: dict[str, Any], run_now: dict[str, Any] | None,
                 baseline: dict[str, Any], base_run: dict[str, Any]) -> dict[str, Any]:
    cal, workload, why = run_calibration(current, run_now)
    cal_b, workload_b, why_b = run_calibration(baseline, base_run)
    reason = None
    if cal_b is None:
        reason = f"baseline: {why_b} (raw wall times of two machines are not compared)"
    elif cal is None:
        reason = f"campaign: {why}"
    elif workload != workload_b:
        reason = f"calibration workloads differ ({workload!r} vs baseline {workload_b!r})"
    return compare_performance(run_now, base_run, cal, cal_b, reason)


def smoke_note(results: dict[str, Any]) -> str:
    """Why the smoke tier is judged by tolerances, with the batches its runs have."""
    protocols = {(float(a["n_batches"]), float(a["batch_length"])) for r in results.get("runs", [])
                 if isinstance(a := r.get("averaging"), dict) and "n_batches" in a and "batch_length" in a}
    batches = ", ".join(f"{b:g} batches of {length * 1e3:g} ms" for b, length in sorted(protocols)) or "a few batches"
    return (f"smoke tier: {batches} per point are too few for a batch-means test with any power "
            "(Welch with a handful of dof at a per-point level of 0.05/m): compared by per-quantity tolerance "
            "(deterministic: same inputs, binaries and decomposition reproduce the run)")


def _plan(current_q: dict[str, Any] | None, base_q: dict[str, Any], run_now: dict[str, Any] | None,
          base_run: dict[str, Any], ramp_end: float | None, ramp_known: bool,
          deterministic_tier: bool) -> tuple[PointTests | None, str | None, str | None]:
    """(tests, method, note) of one quantity before the family is formed."""
    if deterministic_tier or current_q is None or base_q.get("kind") not in ("profile", "scalar"):
        return None, None, None
    if _points_of(current_q) != _points_of(base_q):
        return None, None, None  # compare_quantity names the mismatch
    base_side = screened_side(base_q, base_run, ramp_end, "the baseline")
    now_side = screened_side(current_q, run_now, ramp_end, "the campaign")
    for side in (base_side, now_side):
        if side.refused:
            return None, "refused", side.refusal
    missing = [s.refusal for s in (base_side, now_side) if s.batches is None]
    if missing:
        has_ci = any(_finite(v) for v in _as_list(base_q.get("ci95"))) and any(
            _finite(v) for v in _as_list(current_q.get("ci95")))
        if not has_ci:
            return None, "tolerance", f"{'; '.join(str(m) for m in missing)}: compared by tolerance"
        return None, "ci-overlap", (f"{'; '.join(str(m) for m in missing)}: fell back to 95 % CI overlap "
                                    "(|diff| > ci95 + ci95_b), outside the Holm family")
    tests = point_tests(base_side, now_side)
    notes = []
    if base_side.first_kept or now_side.first_kept:
        notes.append(f"batches before the inlet ramp ends ({ramp_end:g} s) dropped: {base_side.n_kept} baseline "
                     f"and {now_side.n_kept} campaign batches tested")
    if not ramp_known:
        notes.append("inlet ramp not known (no spec read for this run): start-up batches not screened")
    return tests, "welch-holm", "; ".join(notes) or None


def _headline_mdd(quantities: list[dict[str, Any]], context: ComparisonContext, per_point_alpha: float | None,
                  deterministic_tier: bool) -> list[dict[str, Any]]:
    """Per headline quantity of each case (spec ``headline_quantities``), per run: its MDD."""
    rows = []
    for q in quantities:
        wanted = context.headline_quantities.get(str(q["case"])) or ()
        if q["quantity"] not in wanted:
            continue
        mdd = q.get("mdd") or {}
        if mdd.get("median") is not None:
            why = None
        elif deterministic_tier:
            why = "smoke tier: compared by tolerance, no test"
        elif q["verdict"] == "refused":
            why = "refused: " + "; ".join(q["reasons"])
        elif q.get("method") == "welch-holm":
            why = "no point with batch-mean variance on both sides"
        else:
            why = f"no batch means ({q.get('kind')}): compared by {q.get('method')}"
        rows.append({"case": q["case"], "run_id": q["run_id"], "name": q["name"], "quantity": q["quantity"],
                     "unit": q.get("unit"), "mdd": mdd.get("median"), "mdd_min": mdd.get("min"),
                     "mdd_max": mdd.get("max"), "n_tested": q.get("n_tested", 0), "verdict": q["verdict"],
                     "per_point_alpha": per_point_alpha if why is None else None, "why_none": why})
    return rows


def compare_results(current: dict[str, Any], baseline: dict[str, Any],
                    context: ComparisonContext | None = None) -> dict[str, Any]:
    """The whole comparison as written to ``<campaign>/comparison.json``.

    ``context`` (from the case specs, harness compare): each run's inlet-ramp end and the
    cases' headline quantities. Without it no run's ramp is known: the batches are not
    screened, and each tested quantity says so.
    """
    context = context or ComparisonContext(notes=("no case specs read: inlet ramps not known",))
    tier = str(current.get("tier") or baseline.get("tier") or "")
    deterministic_tier = tier == "smoke"
    runs_now = {(r.get("case"), r.get("run_id")): r for r in current.get("runs", [])}
    performance: list[dict[str, Any]] = []

    # Pass 1: what each quantity is judged by, and the tests of the tested ones.
    planned: list[tuple[tuple[Any, Any], dict[str, Any] | None, dict[str, Any], PointTests | None, str | None, str | None]] = []
    for base_run in baseline.get("runs", []):
        key = (base_run.get("case"), base_run.get("run_id"))
        run_now = runs_now.get(key)
        ramp_known = key in context.inlet_ramp_end
        ramp_end = context.inlet_ramp_end.get(key)  # type: ignore[arg-type]
        by_name = {q.get("name"): q for q in (run_now or {}).get("quantities", [])}
        for base_q in base_run.get("quantities", []):
            now_q = by_name.get(base_q.get("name"))
            tests, method, note = _plan(now_q, base_q, run_now, base_run, ramp_end, ramp_known, deterministic_tier)
            planned.append((key, now_q, base_q, tests, method, note))
        performance.append(_performance(current, run_now, baseline, base_run))

    performance = pool_short_runs(performance)

    # Holm over the campaign's family of tested points; the MDD at its per-point level.
    family = [t for *_, t, _, _ in planned if t is not None]
    family_size, per_point_alpha = apply_family(family)

    quantities: list[dict[str, Any]] = []
    for key, now_q, base_q, tests, method, note in planned:
        verdict = compare_quantity(now_q, base_q, deterministic_tier, tests, method, note)
        if key not in runs_now:
            verdict["reasons"] = ["run missing from the campaign"]
        quantities.append({"case": key[0], "run_id": key[1], **verdict})

    groups_now = {(g.get("case"), g.get("group")): g for g in current.get("replicate_groups", []) or []}
    for base_g in baseline.get("replicate_groups", []) or []:
        key = (base_g.get("case"), base_g.get("group"))
        by_name = {q.get("name"): q for q in (groups_now.get(key) or {}).get("quantities", [])}
        for base_q in base_g.get("quantities", []):
            # Replicate means carry a t-based CI over seeds and no batch means: compared by
            # CI overlap (outside the Holm family), or by tolerance without a CI.
            verdict = compare_quantity(by_name.get(base_q.get("name")), base_q, deterministic_tier=False,
                                       note="replicate mean over seeds: no batch means, compared by CI overlap "
                                            "(tolerance where there is no CI)")
            quantities.append({"case": key[0], "run_id": f"group {key[1]}", **verdict})

    base_keys = {(r.get("case"), r.get("run_id")) for r in baseline.get("runs", [])}
    new_runs = [f"{c}/{r}" for (c, r) in runs_now if (c, r) not in base_keys]
    n_fail = sum(q["verdict"] == "fail" for q in quantities) + sum(p["verdict"] == "fail" for p in performance)
    n_refused = sum(q["verdict"] == "refused" for q in quantities)
    methods = {m: sum(q.get("method") == m for q in quantities) for m in ("welch-holm", "tolerance", "ci-overlap", "refused")}
    notes = list(context.notes)
    if deterministic_tier:
        notes.append(smoke_note(current))
    n_no_batches = sum(q.get("method") in ("ci-overlap", "tolerance") and not str(q["run_id"]).startswith("group ")
                       and q.get("kind") in ("profile", "scalar") and not deterministic_tier for q in quantities)
    if n_no_batches:
        notes.append(f"{n_no_batches} NOBM quantit(ies) without batch means on one side: compared by CI overlap "
                     "or tolerance, not by the test (their lines say which side)")
    if n_refused:
        notes.append(f"{n_refused} quantit(ies) refused: their averaging window starts inside the inlet ramp")
    return {
        "schema": 2,
        "campaign": current.get("campaign"),
        "tier": tier,
        "deterministic_tier": deterministic_tier,
        "statistical_test": {
            "test": "Welch t on the batch means after the inlet ramp (Satterthwaite dof)",
            "correction": "Holm step-down",
            "family": "every tested point of every quantity of every run of the campaign",
            "family_wise_alpha": FAMILY_WISE_ALPHA,
            "family_size": family_size,
            "per_point_alpha": per_point_alpha if family_size else None,
            "power": POWER,
            "mdd": f"true difference found with probability {POWER:g} at the per-point level "
                   f"{FAMILY_WISE_ALPHA:g}/m (Holm's first step)",
            "min_batches_after_ramp": MIN_BATCHES_AFTER_RAMP,
            "trend_check": "least-squares slope of the kept batch means, t with B-2 dof, "
                           f"Holm {FAMILY_WISE_ALPHA:g} over the campaign (postproc/batch_trend.py)",
            "applies": not deterministic_tier,
        },
        "methods": methods,
        "notes": notes,
        "headline_mdd": _headline_mdd(quantities, context, per_point_alpha if family_size else None, deterministic_tier),
        "performance_limit": PERFORMANCE_FACTOR,
        "performance_basis": "wall time / the host's calibration (harness/cost/machine_calibration.py)",
        "performance_min_wall_s": MIN_TIMED_WALL_S,
        "n_performance_not_compared": sum(p["verdict"] == "not compared" for p in performance),
        "tolerances": {k: {"absolute": t.absolute, "relative": t.relative, "why": t.why} for k, t in TOLERANCES.items()}
        | {"default": {"absolute": DEFAULT_TOLERANCE.absolute, "relative": DEFAULT_TOLERANCE.relative, "why": DEFAULT_TOLERANCE.why}},
        "passed": n_fail == 0,
        "n_failed": n_fail,
        "n_refused": n_refused,
        "quantities": quantities,
        "performance": performance,
        "runs_not_in_baseline": new_runs,
    }
