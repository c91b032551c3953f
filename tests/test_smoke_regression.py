"""Regression against the committed smoke baseline, for real (README.md, "Regression against a baseline").

The Müller smoke runs are rerun with the solver built here and compared with
cases/baselines/smoke/results.json: an unchanged tree passes; a baseline quantity
edited to disagree fails, and exactly that quantity is flagged. Wall times count
only as multiples of each machine's calibration (harness/regression/comparison.py), so a
slower or busier machine than the baseline's does not fail."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from harness.toolchain_env import REPO_ROOT

pytestmark = pytest.mark.integration

BASELINE = REPO_ROOT / "cases" / "baselines" / "smoke" / "results.json"
HARNESS = [sys.executable, "-m", "harness"]


@pytest.fixture(scope="module")
def muller_smoke(tmp_path_factory: pytest.TempPathFactory) -> Path:
    assert BASELINE.is_file(), f"no committed smoke baseline at {BASELINE}"
    campaign = tmp_path_factory.mktemp("smoke") / "smoke"
    proc = subprocess.run(
        [*HARNESS, "run", "--tier", "smoke", "--case", "muller", "--campaign", str(campaign)],
        capture_output=True, text=True, timeout=600,
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    return campaign


def _compare(campaign: Path, baseline: Path) -> tuple[int, dict]:
    proc = subprocess.run(
        [*HARNESS, "compare", "--campaign", str(campaign), "--baseline", str(baseline), "--case", "muller"],
        capture_output=True, text=True, timeout=300,
    )
    comparison = json.loads((campaign / "comparison.json").read_text())
    return proc.returncode, comparison


@pytest.mark.timeout(900)
def test_unchanged_tree_matches_the_smoke_baseline(muller_smoke: Path) -> None:
    """The physics quantities only: this is the test that catches a physics change
    (the mutation check's restitution mutation), so it must not also depend on how
    busy the machine was (the wall times are the next test's)."""
    _, comparison = _compare(muller_smoke, BASELINE)
    assert comparison["quantities"], "nothing was compared"
    assert {q["run_id"] for q in comparison["quantities"]} == {"U0.6", "U0.9"}
    failed = [f"{q['run_id']}/{q['name']}: {q['reasons']}" for q in comparison["quantities"] if q["verdict"] != "pass"]
    assert not failed, f"flagged against the smoke baseline: {failed}"


@pytest.mark.wall_time
@pytest.mark.timeout(900)
def test_wall_times_are_compared_through_the_calibration(muller_smoke: Path) -> None:
    status, comparison = _compare(muller_smoke, BASELINE)
    slow = [p for p in comparison["performance"] if p["verdict"] == "fail"]
    assert status == 0, f"compare failed: {slow}"
    # Wall times only through the machine calibration: the campaign carries one,
    # and a baseline without one (as the committed one until it is remade) is
    # "not compared", never compared raw against another machine's seconds.
    results = json.loads((muller_smoke / "results.json").read_text())
    assert results["calibration"]["hosts"], "the campaign timed no calibration"
    baseline = json.loads(BASELINE.read_text())
    expected = "pass" if (baseline.get("calibration") or {}).get("hosts") else "not compared"
    # Müller's smoke runs take a few seconds: judged together in the pooled row
    # (harness/regression/comparison.py, MIN_TIMED_WALL_S), each marked "pooled"
    verdicts = {p["verdict"] for p in comparison["performance"] if p["verdict"] != "pooled"}
    assert verdicts == {expected}, comparison["performance"]


@pytest.mark.timeout(900)
def test_edited_baseline_quantity_is_flagged(muller_smoke: Path, tmp_path: Path) -> None:
    baseline = json.loads(BASELINE.read_text())
    run = next(r for r in baseline["runs"] if r["case"] == "muller" and r["run_id"] == "U0.6")
    edited = next(q for q in run["quantities"] if q["quantity"] == "void_fraction")
    means = edited["mean"]
    i = next(k for k, v in enumerate(means) if v is not None)
    means[i] = means[i] + 0.2  # far beyond the 0.005 smoke tolerance and any CI
    (tmp_path / "results.json").write_text(json.dumps(baseline))

    status, comparison = _compare(muller_smoke, tmp_path / "results.json")
    assert status == 1
    flagged = [(q["run_id"], q["name"]) for q in comparison["quantities"] if q["verdict"] == "fail"]
    assert flagged == [("U0.6", edited["name"])]
