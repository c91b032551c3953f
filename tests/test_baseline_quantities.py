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

from harness.regression.comparison import tolerance_for
from harness.toolchain_env import REPO_ROOT

BASELINES = sorted((REPO_ROOT / "cases" / "baselines").glob("*/results.json"))

KNOWN: dict[str, str] = {
    # Li-Janssen's time origin is 4 s (report ch. 7) and the smoke run ends at 50 ms.
    "smoke: empty curve li_janssen/Y0.2 mean_particle_temperature": "time origin 4 s, run 50 ms",
    "smoke: empty curve li_janssen/Y0.4 mean_particle_temperature": "time origin 4 s, run 50 ms",
    "smoke: empty curve li_janssen/Y0.6 mean_particle_temperature": "time origin 4 s, run 50 ms",
    # The three Y_CO2 differ only after the CO2 feed (3.75-4.25 s): identical at 50 ms.
    "smoke: identical runs li_janssen/Y0.2 li_janssen/Y0.4": "CO2 feed starts at 3.75 s",
    "smoke: identical runs li_janssen/Y0.2 li_janssen/Y0.6": "CO2 feed starts at 3.75 s",
    "smoke: identical runs li_janssen/Y0.4 li_janssen/Y0.6": "CO2 feed starts at 3.75 s",
    # Both still on the 0.4 -> 0.6 m/s ramp (1 s) at 50 ms.
    "smoke: identical runs muller/U0.6 muller/U0.9": "both on the inlet ramp at 50 ms",
    # smoke values -0.011 .. 0.0004 (spread 0.011) against 0.03 absolute.
    "smoke: tolerance above range segregation_index": "0.03 against a spread of 0.011",
    # smoke void fractions 0.809 .. 0.818 (spread 0.0093) against 0.01 absolute.
    "smoke: tolerance above range void_fraction": "0.01 against a spread of 0.0093",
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
    assert violations({"runs": [run("a", [300.0, 301.0], 0.10), run("b", [300.0, 302.0], 0.11)]}, "smoke") == [
        "smoke: tolerance above range segregation_index"]
