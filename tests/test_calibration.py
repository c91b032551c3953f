"""The machine calibration follows the machine's load, so that a campaign on a
slower (here: a loaded) machine passes the performance regression.

Two Müller smoke campaigns with the real solver: one on the machine as it is, one
while a CPU hog keeps both cores busy throughout (calibration and runs). Their raw
wall times differ by the load; the campaign under load, compared with the other as
its baseline, must pass, performance included: its calibrated wall times stay
within harness.regression.comparison.PERFORMANCE_FACTOR of the baseline's.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from postproc.campaign_results import campaign_results
from harness.toolchain_env import REPO_ROOT
from harness.regression.comparison import PERFORMANCE_FACTOR

HARNESS = [sys.executable, "-m", "harness"]
HOG = "while True:\n    pass\n"


def _campaign(folder: Path) -> Path:
    proc = subprocess.run(
        [*HARNESS, "run", "--tier", "smoke", "--case", "muller", "--campaign", str(folder), "--no-progress"],
        capture_output=True, text=True, timeout=900, cwd=REPO_ROOT,
    )
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert "calibration of" in proc.stderr, proc.stderr[-2000:]
    return folder


@pytest.fixture
def cpu_hog() -> Iterator[list[subprocess.Popen[bytes]]]:
    """One busy process per core, ended (by pid) when the test ends."""
    hogs = [subprocess.Popen([sys.executable, "-c", HOG]) for _ in range(os.cpu_count() or 1)]
    try:
        yield hogs
    finally:
        for hog in hogs:
            hog.send_signal(signal.SIGKILL)
            hog.wait()


def _calibration_s(campaign: Path) -> float:
    hosts = json.loads((campaign / "calibration.json").read_text())["hosts"]
    (entry,) = hosts.values()
    return float(entry["calibration_s"])


@pytest.mark.integration
@pytest.mark.timeout(2400)
def test_campaign_on_a_loaded_machine_passes_through_the_calibration(
    tmp_path: Path, cpu_hog: list[subprocess.Popen[bytes]]
) -> None:
    for hog in cpu_hog:
        hog.send_signal(signal.SIGSTOP)  # the baseline: the machine without the hog
    baseline = _campaign(tmp_path / "baseline")
    for hog in cpu_hog:
        hog.send_signal(signal.SIGCONT)
    loaded = _campaign(tmp_path / "loaded")
    for hog in cpu_hog:
        assert hog.poll() is None, "the CPU hog ended early"

    campaign_results(baseline, progress=False)  # its results.json is the baseline
    proc = subprocess.run(
        [*HARNESS, "compare", "--campaign", str(loaded), "--baseline", str(baseline), "--case", "muller"],
        capture_output=True, text=True, timeout=600, cwd=REPO_ROOT,
    )
    assert (loaded / "comparison.json").is_file(), proc.stdout[-3000:] + proc.stderr[-3000:]
    comparison = json.loads((loaded / "comparison.json").read_text())
    results = json.loads((loaded / "results.json").read_text())
    assert results["calibration"]["hosts"], "results.json does not carry the calibration"
    assert all(r.get("host") in results["calibration"]["hosts"] for r in results["runs"])

    calibration_ratio = _calibration_s(loaded) / _calibration_s(baseline)
    walls = {p["run_id"]: (p["wall_time_s"], p["baseline_wall_time_s"], p["ratio"]) for p in comparison["performance"]}
    measured = f"calibration loaded/baseline {calibration_ratio:.2f}; (wall, baseline wall, calibrated ratio) {walls}"
    print(measured)
    assert calibration_ratio > 1.0, f"the hog did not slow the calibration down: {measured}"
    # the Müller smoke runs (a few seconds each) are judged together: the pooled row
    # (harness/regression/comparison.py, MIN_TIMED_WALL_S) is the verdict that counts
    judged = [p for p in comparison["performance"] if p["verdict"] != "pooled"]
    assert judged and {p["verdict"] for p in judged} == {"pass"}, measured
    assert all(1 / PERFORMANCE_FACTOR <= p["ratio"] <= PERFORMANCE_FACTOR for p in judged), measured
    assert proc.returncode == 0, proc.stdout[-3000:]
