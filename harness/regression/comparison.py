"""Regression of a campaign against a baseline: pure functions of two results.json dicts.

A baseline is a campaign ``results.json`` (contracts/RESULTS.md) that was accepted.
Quantities are matched by (case, run_id, name) and point index. A point is flagged

* when both sides carry a 95 % CI and the intervals no longer overlap:
  ``|mean - mean_b| > ci95 + ci95_b``;
* when it is *deterministic* and moves beyond its tolerance:
  ``|mean - mean_b| > max(abs_tol(quantity), rel_tol(quantity) * |mean_b|)``.
  Deterministic means: the campaign is of the ``smoke`` tier (same inputs, same
  binaries and decomposition reproduce a short run; its few batches give CIs too
  wide to catch a regression), or the point has no CI on either side (a curve
  without replicates).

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

Everything here is a pure function of the two results dicts, so it is tested on
synthetic campaigns without running anything.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

PERFORMANCE_FACTOR = 1.75  # calibrated wall time / baseline's; why 1.75: module docstring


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
# well below the effect of a changed model (a drag law or contact change shifts
# these by several times the tolerance).
TOLERANCES: dict[str, Tolerance] = {
    "void_fraction": Tolerance(0.01, 0.0, "gas volume fraction, absolute 0.01"),
    "particle_vertical_velocity_std": Tolerance(0.02, 0.05, "m/s: 0.02 absolute or 5 %"),
    "particle_vertical_velocity": Tolerance(0.02, 0.05, "m/s: 0.02 absolute or 5 %"),
    "particle_temperature": Tolerance(0.2, 0.0, "K: 0.2 absolute"),
    "segregation_index": Tolerance(0.03, 0.0, "dimensionless: 0.03 absolute"),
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
        import numpy as np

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


def compare_quantity(
    current: dict[str, Any] | None, base: dict[str, Any], deterministic_tier: bool
) -> dict[str, Any]:
    """Verdict for one quantity: pass, fail (with reasons) or missing."""
    quantity = str(base.get("quantity") or base.get("name"))
    tol = tolerance_for(quantity)
    out: dict[str, Any] = {
        "name": base.get("name"),
        "kind": base.get("kind"),
        "quantity": quantity,
        "unit": base.get("unit"),
        "tolerance": {"absolute": tol.absolute, "relative": tol.relative},
        "n_points": len(_as_list(base.get("mean"))),
        "n_flagged": 0,
        "max_abs_difference": None,
        "reasons": [],
    }
    if current is None:
        out["verdict"] = "fail"
        out["reasons"].append("quantity missing from the campaign")
        return out
    m, c, mb, cb, problem = _aligned(current, base)
    if problem:
        out["verdict"] = "fail"
        out["reasons"].append(problem)
        return out
    flagged_ci: list[int] = []
    flagged_tol: list[int] = []
    flagged_missing: list[int] = []
    max_diff = 0.0
    for i, (mi, ci, mbi, cbi) in enumerate(zip(m, c, mb, cb)):
        if not _finite(mbi) and not _finite(mi):
            continue  # both empty (e.g. a box no particle visited): nothing to compare
        if not _finite(mi) or not _finite(mbi):
            flagged_missing.append(i)
            continue
        diff = abs(mi - mbi)
        max_diff = max(max_diff, diff)
        has_ci = _finite(ci) and _finite(cbi)
        if has_ci and diff > ci + cbi:
            flagged_ci.append(i)
        if (deterministic_tier or not has_ci) and diff > tol.allowed(mbi):
            flagged_tol.append(i)
    out["max_abs_difference"] = max_diff
    flagged = sorted(set(flagged_ci) | set(flagged_tol) | set(flagged_missing))
    out["n_flagged"] = len(flagged)
    if flagged_ci:
        out["reasons"].append(f"95% CIs no longer overlap at {len(flagged_ci)} point(s), first index {flagged_ci[0]}")
    if flagged_tol:
        out["reasons"].append(
            f"moved beyond tolerance ({tol.why}) at {len(flagged_tol)} point(s), first index {flagged_tol[0]}"
        )
    if flagged_missing:
        out["reasons"].append(f"value present on one side only at {len(flagged_missing)} point(s)")
    out["verdict"] = "fail" if flagged else "pass"
    return out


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


def compare_results(current: dict[str, Any], baseline: dict[str, Any]) -> dict[str, Any]:
    """The whole comparison as written to ``<campaign>/comparison.json``."""
    tier = str(current.get("tier") or baseline.get("tier") or "")
    deterministic_tier = tier == "smoke"
    runs_now = {(r.get("case"), r.get("run_id")): r for r in current.get("runs", [])}
    quantities: list[dict[str, Any]] = []
    performance: list[dict[str, Any]] = []

    for base_run in baseline.get("runs", []):
        key = (base_run.get("case"), base_run.get("run_id"))
        run_now = runs_now.get(key)
        by_name = {q.get("name"): q for q in (run_now or {}).get("quantities", [])}
        for base_q in base_run.get("quantities", []):
            verdict = compare_quantity(by_name.get(base_q.get("name")), base_q, deterministic_tier)
            if run_now is None:
                verdict["reasons"] = ["run missing from the campaign"]
            quantities.append({"case": key[0], "run_id": key[1], **verdict})
        performance.append(_performance(current, run_now, baseline, base_run))

    groups_now = {(g.get("case"), g.get("group")): g for g in current.get("replicate_groups", []) or []}
    for base_g in baseline.get("replicate_groups", []) or []:
        key = (base_g.get("case"), base_g.get("group"))
        by_name = {q.get("name"): q for q in (groups_now.get(key) or {}).get("quantities", [])}
        for base_q in base_g.get("quantities", []):
            # Replicate means carry a t-based CI over seeds: compare those by overlap
            # (a replicate mean is not deterministic across seeds' chaotic runs).
            verdict = compare_quantity(by_name.get(base_q.get("name")), base_q, deterministic_tier=False)
            quantities.append({"case": key[0], "run_id": f"group {key[1]}", **verdict})

    base_keys = {(r.get("case"), r.get("run_id")) for r in baseline.get("runs", [])}
    new_runs = [f"{c}/{r}" for (c, r) in runs_now if (c, r) not in base_keys]
    n_fail = sum(q["verdict"] == "fail" for q in quantities) + sum(p["verdict"] == "fail" for p in performance)
    return {
        "schema": 1,
        "campaign": current.get("campaign"),
        "tier": tier,
        "deterministic_tier": deterministic_tier,
        "performance_limit": PERFORMANCE_FACTOR,
        "performance_basis": "wall time / the host's calibration (harness/cost/machine_calibration.py)",
        "n_performance_not_compared": sum(p["verdict"] == "not compared" for p in performance),
        "tolerances": {k: {"absolute": t.absolute, "relative": t.relative, "why": t.why} for k, t in TOLERANCES.items()}
        | {"default": {"absolute": DEFAULT_TOLERANCE.absolute, "relative": DEFAULT_TOLERANCE.relative, "why": DEFAULT_TOLERANCE.why}},
        "passed": n_fail == 0,
        "n_failed": n_fail,
        "quantities": quantities,
        "performance": performance,
        "runs_not_in_baseline": new_runs,
    }
