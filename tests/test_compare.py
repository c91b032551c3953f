"""`harness compare`: regression of a campaign against a baseline (README.md, "Regression against a baseline").

The campaigns are synthetic (tests/fixtures/synthetic_campaign.py writes run folders per
contracts/RUN_FOLDER.md), post-processed by the real postproc into results.json; the
command is run for real as a subprocess.
"""

from __future__ import annotations

import copy
import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from harness.regression.baseline import BaselineError, run_compare
from harness.regression.comparison import compare_quantity, compare_results, tolerance_for
from postproc.campaign_results import campaign_results
from fixtures.synthetic_campaign import write_campaign


@pytest.fixture(scope="module")
def campaign(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = write_campaign(tmp_path_factory.mktemp("cmp") / "smoke")
    campaign_results(root)
    return root


def _compare(campaign: Path, baseline: Path | None) -> subprocess.CompletedProcess[str]:
    cmd = [sys.executable, "-m", "harness", "compare", "--campaign", str(campaign)]
    if baseline is not None:
        cmd += ["--baseline", str(baseline)]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120)


def _baseline_copy(campaign: Path, tmp_path: Path) -> tuple[Path, dict[str, Any]]:
    folder = tmp_path / "baseline"
    folder.mkdir()
    data = json.loads((campaign / "results.json").read_text())
    return folder, data


def _write(folder: Path, data: dict[str, Any]) -> Path:
    (folder / "results.json").write_text(json.dumps(data))
    return folder


def test_campaign_against_itself_passes(campaign: Path, tmp_path: Path) -> None:
    folder, data = _baseline_copy(campaign, tmp_path)
    proc = _compare(campaign, _write(folder, data))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    comparison = json.loads((campaign / "comparison.json").read_text())
    assert comparison["passed"] is True
    n_quantities = sum(len(r["quantities"]) for r in data["runs"])
    assert len([q for q in comparison["quantities"] if not q["run_id"].startswith("group ")]) == n_quantities
    assert all(p["verdict"] == "pass" and p["ratio"] == pytest.approx(1.0) for p in comparison["performance"])
    assert "verdict: PASS" in proc.stdout


def test_edited_baseline_quantity_fails(campaign: Path, tmp_path: Path) -> None:
    folder, data = _baseline_copy(campaign, tmp_path)
    muller = next(r for r in data["runs"] if r["case"] == "muller" and r["run_id"] == "U0.6")
    q = next(q for q in muller["quantities"] if q["quantity"] == "void_fraction")
    # Move one point by far more than both CIs and the smoke tolerance.
    q["mean"][3] = q["mean"][3] + 10 * q["ci95"][3] + 0.1
    proc = _compare(campaign, _write(folder, data))
    assert proc.returncode == 1, proc.stdout + proc.stderr
    comparison = json.loads((campaign / "comparison.json").read_text())
    failed = [x for x in comparison["quantities"] if x["verdict"] == "fail"]
    assert [(x["case"], x["run_id"], x["name"]) for x in failed] == [("muller", "U0.6", q["name"])]
    assert failed[0]["n_flagged"] == 1
    # the smoke tier is judged by its tolerances (3 batches: no test with power; comparison.py)
    assert any("moved beyond tolerance" in r for r in failed[0]["reasons"])
    assert "note: smoke tier: 4 batches of 200 ms per point are too few" in proc.stdout
    assert "FAIL" in proc.stdout


def test_slowdown_beyond_the_factor_fails_performance(campaign: Path, tmp_path: Path) -> None:
    folder, data = _baseline_copy(campaign, tmp_path)
    link = next(r for r in data["runs"] if r["case"] == "link" and r["run_id"] == "B2")
    link["wall_time_s"] = link["wall_time_s"] / 1.9  # the campaign is now 1.9x slower than this
    proc = _compare(campaign, _write(folder, data))
    assert proc.returncode == 1, proc.stdout + proc.stderr
    comparison = json.loads((campaign / "comparison.json").read_text())
    perf = {(p["case"], p["run_id"]): p for p in comparison["performance"]}
    assert perf[("link", "B2")]["verdict"] == "fail"
    assert perf[("link", "B2")]["ratio"] == pytest.approx(1.9)
    assert all(p["verdict"] == "pass" for k, p in perf.items() if k != ("link", "B2"))
    assert all(q["verdict"] == "pass" for q in comparison["quantities"])


def test_slowdown_within_the_factor_passes(campaign: Path, tmp_path: Path) -> None:
    folder, data = _baseline_copy(campaign, tmp_path)
    for run in data["runs"]:
        run["wall_time_s"] = run["wall_time_s"] / 1.6
    proc = _compare(campaign, _write(folder, data))
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_a_baseline_machine_twice_as_fast_is_compared_through_the_calibration(
    campaign: Path, tmp_path: Path
) -> None:
    # The baseline ran on a machine twice as fast (half the wall times, half the
    # calibration) and on another host: an unchanged tree passes.
    folder, data = _baseline_copy(campaign, tmp_path)
    entry = data["calibration"]["hosts"].pop("synthetic-host")
    data["calibration"]["hosts"]["fast-host"] = entry | {"host": "fast-host",
                                                         "calibration_s": entry["calibration_s"] / 2}
    for run in data["runs"]:
        run["wall_time_s"] /= 2
        run["host"] = "fast-host"
    proc = _compare(campaign, _write(folder, data))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    comparison = json.loads((campaign / "comparison.json").read_text())
    assert all(p["verdict"] == "pass" and p["ratio"] == pytest.approx(1.0) for p in comparison["performance"])


def test_a_baseline_without_calibration_is_not_compared_raw(campaign: Path, tmp_path: Path) -> None:
    # As the smoke baseline committed before calibrations existed: its wall times
    # are half the campaign's, but without a yardstick they say nothing.
    folder, data = _baseline_copy(campaign, tmp_path)
    del data["calibration"]
    for run in data["runs"]:
        run.pop("host", None)
        run["wall_time_s"] /= 2
    proc = _compare(campaign, _write(folder, data))
    assert proc.returncode == 0, proc.stdout + proc.stderr
    comparison = json.loads((campaign / "comparison.json").read_text())
    assert comparison["performance"] and all(p["verdict"] == "not compared" for p in comparison["performance"])
    assert all("baseline: no calibration" in p["reason"] for p in comparison["performance"])
    assert comparison["n_performance_not_compared"] == len(comparison["performance"])
    assert "not compared: baseline: no calibration" in proc.stdout


def _one_run(wall: float, calibration: float | None, host: str = "h") -> dict[str, Any]:
    results: dict[str, Any] = {"tier": "smoke", "runs": [
        {"case": "c", "run_id": "r", "host": host, "wall_time_s": wall, "quantities": []}]}
    if calibration is not None:
        results["calibration"] = {"hosts": {host: {"calibration_s": calibration, "workload": "w"}}}
    return results


@pytest.mark.parametrize(
    ("wall", "calibration", "verdict"),
    [
        (80.0, 2.0, "pass"),  # a machine 2x slower: both wall and calibration doubled
        (80.0, 1.0, "fail"),  # same machine speed, solver 2x slower
        (40.0, 1.0, "pass"),  # unchanged
        (72.0, 1.0, "fail"),  # 1.8x: beyond the factor 1.75
        (64.0, 1.0, "pass"),  # 1.6x: within
    ],
)
def test_calibrated_wall_time_verdicts(wall: float, calibration: float, verdict: str) -> None:
    baseline = _one_run(40.0, 1.0, host="baseline-host")
    result = compare_results(_one_run(wall, calibration, host="slow-host"), baseline)
    (perf,) = result["performance"]
    assert perf["verdict"] == verdict
    assert perf["ratio"] == pytest.approx((wall / calibration) / 40.0)
    assert result["passed"] is (verdict == "pass")


def _runs(walls: dict[str, float], calibration: float = 1.0) -> dict[str, Any]:
    return {"tier": "smoke", "calibration": {"hosts": {"h": {"calibration_s": calibration, "workload": "w"}}},
            "runs": [{"case": "c", "run_id": r, "host": "h", "wall_time_s": w, "quantities": []} for r, w in walls.items()]}


# The committed smoke baseline's Li-Janssen runs (one bed, one step count: 2.28-3.33 s)
# and a Patil run; comparison.py's docstring has why runs under 10 s are pooled.
SHORT_BASELINE = {"Y0.2": 3.204, "Y0.4": 3.331, "Y0.6": 2.278, "M75": 21.8}


def test_short_runs_are_judged_together() -> None:
    # the unchanged tree's Y0.6 at 3.64 s: x1.60 alone (x1.77 with that night's
    # calibration), x1.15 in the pool, which passes
    result = compare_results(_runs({"Y0.2": 3.4, "Y0.4": 3.2, "Y0.6": 3.64, "M75": 22.0}), _runs(SHORT_BASELINE))
    perf = {p["run_id"]: p for p in result["performance"]}
    assert [perf[r]["verdict"] for r in ("Y0.2", "Y0.4", "Y0.6", "M75")] == ["pooled", "pooled", "pooled", "pass"]
    assert perf["Y0.6"]["ratio"] == pytest.approx(3.64 / 2.278)
    assert "both < 10 s" in perf["Y0.6"]["reason"]
    pooled = perf["3 run(s) under 10 s"]
    assert pooled["pooled_row"] and pooled["runs"] == ["c/Y0.2", "c/Y0.4", "c/Y0.6"]
    assert pooled["ratio"] == pytest.approx((3.4 + 3.2 + 3.64) / (3.204 + 3.331 + 2.278))
    assert pooled["verdict"] == "pass" and result["passed"] is True


def test_pooled_short_runs_twice_as_slow_fail() -> None:
    slow = {r: 2 * w for r, w in SHORT_BASELINE.items() if r != "M75"} | {"M75": 21.8}
    result = compare_results(_runs(slow, calibration=1.0), _runs(SHORT_BASELINE))
    perf = {p["run_id"]: p for p in result["performance"]}
    assert perf["3 run(s) under 10 s"]["verdict"] == "fail"
    assert perf["3 run(s) under 10 s"]["ratio"] == pytest.approx(2.0)
    assert result["passed"] is False and result["n_failed"] == 1
    # the same runs on a machine twice as slow (calibration doubled) pass
    assert compare_results(_runs({r: 2 * w for r, w in SHORT_BASELINE.items()}, calibration=2.0),
                           _runs(SHORT_BASELINE))["passed"] is True


def test_a_short_run_that_became_long_is_judged_alone() -> None:
    result = compare_results(_runs({"Y0.2": 3.2, "Y0.4": 3.3, "Y0.6": 12.0, "M75": 21.8}), _runs(SHORT_BASELINE))
    perf = {p["run_id"]: p for p in result["performance"]}
    assert perf["Y0.6"]["verdict"] == "fail" and perf["Y0.6"]["ratio"] == pytest.approx(12.0 / 2.278)
    assert perf["2 run(s) under 10 s"]["verdict"] == "pass"


def test_performance_not_compared_without_calibration_on_either_side() -> None:
    for current, baseline, reason in (
        (_one_run(8.0, 1.0), _one_run(4.0, None), "baseline: no calibration recorded"),
        (_one_run(80.0, None), _one_run(4.0, 1.0), "campaign: no calibration recorded"),
        (_one_run(8.0, 1.0, host="other"), _one_run(4.0, 1.0) | {"calibration": {"hosts": {
            "a": {"calibration_s": 1.0}, "b": {"calibration_s": 1.0}}}}, "baseline: no calibration for host 'h'"),
    ):
        result = compare_results(current, baseline)
        (perf,) = result["performance"]
        assert perf["verdict"] == "not compared" and perf["ratio"] is None
        assert perf["reason"].startswith(reason), perf["reason"]
        assert result["passed"] is True


def test_other_calibration_workload_is_not_compared() -> None:
    current = _one_run(80.0, 1.0)
    current["calibration"]["hosts"]["h"]["workload"] = "w2"
    (perf,) = compare_results(current, _one_run(40.0, 1.0))["performance"]
    assert perf["verdict"] == "not compared" and "workloads differ" in perf["reason"]


def test_missing_baseline_is_bad_input(campaign: Path, tmp_path: Path) -> None:
    proc = _compare(campaign, tmp_path / "nowhere")
    assert proc.returncode == 2
    assert "does not exist" in proc.stderr


def test_quantity_missing_from_campaign_fails(campaign: Path) -> None:
    current = json.loads((campaign / "results.json").read_text())
    baseline = copy.deepcopy(current)
    patil = next(r for r in current["runs"] if r["case"] == "patil")
    patil["quantities"] = patil["quantities"][1:]
    result = compare_results(current, baseline)
    assert result["passed"] is False
    missing = [q for q in result["quantities"] if q["verdict"] == "fail"]
    assert len(missing) == 1 and "missing" in missing[0]["reasons"][0]


def _profile(mean: list[float], ci: list[float] | None) -> dict[str, Any]:
    return {"name": "p", "kind": "profile", "quantity": "void_fraction", "x": [0.0, 1.0], "mean": mean, "ci95": ci}


def test_deterministic_smoke_tolerance_catches_shift_inside_wide_ci() -> None:
    # Smoke tier: CIs from 3-4 batches are wide; a shift of 0.03 in void fraction
    # overlaps them but exceeds the documented 0.005 tolerance.
    base = _profile([0.50, 0.60], [0.1, 0.1])
    moved = _profile([0.53, 0.60], [0.1, 0.1])
    assert compare_quantity(moved, base, deterministic_tier=True)["verdict"] == "fail"
    assert compare_quantity(moved, base, deterministic_tier=False)["verdict"] == "pass"
    within = _profile([0.503, 0.60], [0.1, 0.1])
    assert compare_quantity(within, base, deterministic_tier=True)["verdict"] == "pass"
    assert tolerance_for("void_fraction").allowed(0.5) == pytest.approx(0.005)


def test_both_sides_empty_point_is_not_a_regression() -> None:
    nan = float("nan")
    base = _profile([nan, 0.6], [nan, 0.01])
    assert compare_quantity(_profile([nan, 0.6], [nan, 0.01]), base, True)["verdict"] == "pass"
    assert compare_quantity(_profile([0.5, 0.6], [0.01, 0.01]), base, True)["verdict"] == "fail"



def test_compare_post_processes_a_campaign_without_results(campaign: Path, tmp_path: Path) -> None:
    # the regression reads results.json only; `harness compare` (the orchestration) makes it first
    fresh = write_campaign(tmp_path / "smoke")
    assert not (fresh / "results.json").exists()
    folder, data = _baseline_copy(campaign, tmp_path)
    proc = _compare(fresh, _write(folder, data))
    assert (fresh / "results.json").is_file(), proc.stderr
    assert proc.returncode == 0, proc.stdout + proc.stderr  # same synthetic seed: same numbers


def test_regression_without_results_json_says_so(tmp_path: Path) -> None:
    fresh = write_campaign(tmp_path / "smoke")
    with pytest.raises(BaselineError, match="results.json does not exist"):
        run_compare(fresh, None)
    assert not (fresh / "results.json").exists()
