"""Quantities of the committed baselines that can fail (issue 21, "Smoke and nightly quantities
that can fail"): on every cases/baselines/<tier>/results.json

* no empty curve: a curve with fewer than 2 values compares nothing, so any result passes;
* no two runs of a case identical by construction: two runs whose every shared quantity is
  equal to the last bit (e.g. two inlet velocities still on the same ramp at the end of a
  50 ms run) test one thing twice and the second condition not at all;
* no tolerance above the quantity's own range: where a tier is judged by tolerance
  (smoke: every quantity; other tiers: curves without a CI), a tolerance wider than the
  spread of that quantity over the tier's runs and points cannot tell any two of them apart.

KNOWN holds what the committed baselines still break, each with why; the test fails on any
violation not listed and on any listed one that is gone (so the list only shrinks, and a
fix removes its line). Fixing them changes what the smoke tier computes, so each needs the
smoke baseline regenerated from a real run (cases/baselines/README.md).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from harness.regression.comparison import TOLERANCES, tolerance_for
from harness.toolchain_env import REPO_ROOT

BASELINES = sorted((REPO_ROOT / "cases" / "baselines").glob("*/results.json"))

KNOWN: dict[str, str] = {
    # (empty: the smoke baseline of 98916db breaks none; issue 21 fixed the nine of 02fd801:
    # Li-Janssen's empty curves and identical runs, Muller's identical runs, by
    # reduce.schedule_scale; the void-fraction and segregation tolerances, lowered to
    # 0.005 and 0.002 below the smoke spreads 0.0102 and 0.0113)
}


def _values(q: dict[str, Any]) -> np.ndarray:
    mean = q.get("mean")
    mean = [mean] if not isinstance(mean, list) else mean
    return np.array([v for v in mean if v is not None and math.isfinite(v)], dtype=float)


def _has_ci(q: dict[str, Any]) -> bool:
    ci = q.get("ci95")
    ci = [ci] if not isinstance(ci, list) else ci
    return any(v is not None and math.isfinite(v) for v in ci)


def violations(results: dict[str, Any], tier: str) -> list[str]:
    found = []
    runs = results.get("runs", [])
    for run in runs:
        for q in run.get("quantities", []):
            if q.get("kind") == "curve" and _values(q).size < 2:
                found.append(f"{tier}: empty curve {run['case']}/{run['run_id']} {q['name']}")
    for i, a in enumerate(runs):
        for b in runs[i + 1:]:
            if a["case"] != b["case"]:
                continue
            qa = {q["name"]: q.get("mean") for q in a.get("quantities", [])}
            qb = {q["name"]: q.get("mean") for q in b.get("quantities", [])}
            shared = [n for n in qa if n in qb]
            if shared and all(json.dumps(qa[n]) == json.dumps(qb[n]) for n in shared):
                found.append(f"{tier}: identical runs {a['case']}/{a['run_id']} {b['case']}/{b['run_id']}")
    by_kind: dict[str, list[np.ndarray]] = {}
    for run in runs + list(results.get("replicate_groups") or []):
        for q in run.get("quantities", []):
            if tier == "smoke" or (q.get("kind") == "curve" and not _has_ci(q)):
                by_kind.setdefault(str(q.get("quantity")), []).append(_values(q))
    for kind, arrays in sorted(by_kind.items()):
        v = np.concatenate(arrays)
        if v.size < 2:
            continue
        spread = float(v.max() - v.min())
        if tolerance_for(kind).allowed(float(np.median(np.abs(v)))) >= spread:
            found.append(f"{tier}: tolerance above range {kind}")
    return found


@pytest.mark.parametrize("baseline", BASELINES, ids=[p.parent.name for p in BASELINES])
def test_baseline_quantities_can_fail(baseline: Path) -> None:
    tier = baseline.parent.name
    found = violations(json.loads(baseline.read_text()), tier)
    known = {k for k in KNOWN if k.startswith(f"{tier}:")}
    new = sorted(set(found) - known)
    gone = sorted(known - set(found))
    assert not new, f"quantities of the {tier} baseline that cannot fail: {new}"
    assert not gone, f"fixed (remove from KNOWN): {gone}"


def test_each_kind_of_violation_is_detected() -> None:
    # Planted defects on a small results dict: an empty curve, two identical runs, a
    # tolerance wider than the values' spread; and a clean one with none.
    def run(run_id: str, temps: list[float | None], seg: float) -> dict[str, Any]:
        return {"case": "c", "run_id": run_id, "quantities": [
            {"name": "T", "kind": "curve", "quantity": "particle_temperature", "mean": temps, "ci95": None},
            {"name": "s", "kind": "scalar", "quantity": "segregation_index", "mean": seg, "ci95": 0.001}]}
    clean = {"runs": [run("a", [300.0, 301.0], 0.10), run("b", [300.0, 302.0], 0.20)]}
    assert violations(clean, "smoke") == []
    assert violations({"runs": [run("a", [], 0.1), run("b", [300.0, 302.0], 0.2)]}, "nightly") == [
        "nightly: empty curve c/a T"]
    assert violations({"runs": [run("a", [300.0, 301.0], 0.1), run("b", [300.0, 301.0], 0.1)]}, "nightly") == [
        "nightly: identical runs c/a c/b"]
    assert violations({"runs": [run("a", [300.0, 301.0], 0.100), run("b", [300.0, 302.0], 0.101)]}, "smoke") == [
        "smoke: tolerance above range segregation_index"]


ALL_BASELINES = sorted((REPO_ROOT / "cases" / "baselines").rglob("results.json"))


@pytest.mark.parametrize("baseline", ALL_BASELINES, ids=[str(p.parent.relative_to(REPO_ROOT / "cases" / "baselines"))
                                                        for p in ALL_BASELINES])
def test_every_baseline_quantity_has_its_own_tolerance(baseline: Path) -> None:
    """The default (2 % of the baseline value) fits no kind in particular: a velocity of
    0.19 m/s would get 0.004 m/s, below the 0.018 m/s a change of decomposition moves
    it (harness/regression/comparison.py, TOLERANCES); the visit-weighted velocity had it
    until 2026-12-25. Each quantity kind a committed baseline holds has its own entry."""
    results = json.loads(baseline.read_text())
    kinds = {str(q.get("quantity")) for run in results.get("runs", []) + list(results.get("replicate_groups") or [])
             for q in run.get("quantities", [])}
    assert kinds, f"{baseline} holds no quantity"
    assert not sorted(k for k in kinds if k not in TOLERANCES), f"kinds on the default tolerance in {baseline}"
