"""The nightly pipeline: systemd user units checked by systemd-analyze, the dated
campaign folders' history index and `harness history`, on synthetic nights."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from harness.pipeline.history import HISTORY_FILE, headline, read_history

REPO_ROOT = Path(__file__).resolve().parent.parent
PYTHON = sys.executable


def _install(unit_dir: Path, *extra: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [PYTHON, "-m", "harness.pipeline.systemd", "install", "--unit-dir", str(unit_dir),
         "--nightly-root", str(unit_dir / "nightly"), "--no-enable", *extra],
        capture_output=True, text=True, cwd=REPO_ROOT, timeout=60,
    )


@pytest.mark.timeout(120)
def test_timer_units_pass_systemd_analyze_and_run_make_nightly(tmp_path: Path) -> None:
    proc = _install(tmp_path)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    service = (tmp_path / "cfddem-nightly.service").read_text()
    timer = (tmp_path / "cfddem-nightly.timer").read_text()
    assert re.search(r"^OnCalendar=\*-\*-\* 01:00:00$", timer, re.M)
    assert re.search(r"^Unit=cfddem-nightly.service$", timer, re.M)
    exec_start = re.search(r"^ExecStart=(.*)$", service, re.M).group(1).split()
    assert Path(exec_start[0]).name == "make" and exec_start[1:] == ["-C", str(REPO_ROOT), "nightly"]
    assert f"NIGHTLY_ROOT={tmp_path / 'nightly'}" in service
    # What that command runs: make's dry run of the nightly target.
    dry = subprocess.run([exec_start[0], "-n", *exec_start[1:]], capture_output=True, text=True, timeout=60)
    assert dry.returncode == 0, dry.stderr
    assert re.search(r"^\S*harness pipeline nightly --scheduler local --on-regression exit$", dry.stdout, re.M), dry.stdout
    # The calendar expression is a real one: systemd computes its next elapse.
    cal = subprocess.run(["systemd-analyze", "calendar", "*-*-* 01:00:00"], capture_output=True, text=True, timeout=60)
    assert cal.returncode == 0 and "Next elapse" in cal.stdout


@pytest.mark.timeout(120)
def test_systemd_analyze_rejects_a_broken_timer(tmp_path: Path) -> None:
    """The verification is not blind: an impossible calendar time fails the install."""
    proc = _install(tmp_path, "--on-calendar", "*-*-* 25:61:00")
    assert proc.returncode == 1
    assert "systemd-analyze verify failed" in proc.stderr


def _night(root: Path, date: str, commit: str, void_fraction: float, wall: float, calibration: float,
           passed: bool) -> Path:
    folder = root / f"{date}-{commit}"
    folder.mkdir(parents=True)
    quantities = [
        {"name": "voidfraction_y16.4", "kind": "profile", "quantity": "void_fraction", "unit": "-",
         "x": [0.01, 0.02, 0.03], "mean": [void_fraction - 0.01, void_fraction, void_fraction + 0.01],
         "ci95": [0.02, 0.02, 0.02]},
        {"name": "segregation_index", "kind": "curve", "quantity": "segregation_index", "unit": "-",
         "t": [0.0, 1.0, 2.0], "mean": [0.9, 0.5, None], "ci95": [0.1, 0.05, None]},
        {"name": "mean_temperature_end", "kind": "scalar", "quantity": "particle_temperature", "unit": "K",
         "mean": 330.5, "ci95": 0.4},
    ]
    results = {"schema": 1, "campaign": folder.name, "tier": "nightly",
               "runs": [{"case": "muller", "run_id": "U0.6", "state": "finished", "wall_time_s": wall,
                         "quantities": quantities}], "replicate_groups": [], "failures": []}
    (folder / "results.json").write_text(json.dumps(results))
    (folder / "comparison.json").write_text(json.dumps({"passed": passed, "n_failed": 0 if passed else 2}))
    (folder / "calibration.json").write_text(json.dumps({"seconds": calibration}))
    return folder


@pytest.mark.timeout(120)
def test_history_of_synthetic_nights(tmp_path: Path) -> None:
    nights = [("2026-12-01", "aaaa", 0.45, 100.0, 2.0, True), ("2026-12-02", "bbbb", 0.46, 210.0, 4.0, True),
              ("2026-12-03", "cccc", 0.52, 400.0, 2.0, False)]
    for date, commit, eps, wall, cal, passed in nights:
        folder = _night(tmp_path, date, commit, eps, wall, cal, passed)
        proc = subprocess.run([PYTHON, "-m", "harness.pipeline.history", str(folder), "--commit", commit,
                               "--verdict-status", "0" if passed else "1"],
                              capture_output=True, text=True, cwd=REPO_ROOT, timeout=60)
        assert proc.returncode == 0, proc.stderr
    entries, problems = read_history(tmp_path)
    assert problems == [] and [e.commit for e in entries] == ["aaaa", "bbbb", "cccc"]
    # wall time in calibration units: a machine twice as slow (night 2) reads the same
    assert [e.runs[0].calibrated_wall_time for e in entries] == [50.0, 52.5, 200.0]
    assert [e.verdict for e in entries] == ["pass", "pass", "fail"]
    profile = entries[2].runs[0].headlines[0]
    assert profile.reduction == "profile mean" and profile.mean == pytest.approx(0.52) and profile.ci95 == 0.02

    proc = subprocess.run([PYTHON, "-m", "harness", "history", "--root", str(tmp_path), "--last", "2"],
                          capture_output=True, text=True, cwd=REPO_ROOT, timeout=60)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert lines[1].startswith("2026-12-02") and lines[2].startswith("2026-12-03") and "aaaa" not in proc.stdout
    assert "fail" in lines[2] and "200" in lines[2]
    assert "muller/U0.6 voidfraction_y16.4 (profile mean): 0.52 +- 0.02" in proc.stdout

    # A line cut off by a full disk is reported with its line number, not skipped silently.
    with (tmp_path / HISTORY_FILE).open("a") as out:
        out.write('{"date": "2026-12-04", "comm')
    proc = subprocess.run([PYTHON, "-m", "harness", "history", "--root", str(tmp_path)],
                          capture_output=True, text=True, cwd=REPO_ROOT, timeout=60)
    assert proc.returncode == 1 and f"{HISTORY_FILE}:4: not a history line" in proc.stderr


def test_headline_reductions() -> None:
    curve = headline({"name": "s", "kind": "curve", "mean": [1.0, 2.0, None], "ci95": [0.1, 0.2, None]})
    assert (curve.reduction, curve.mean, curve.ci95) == ("last sample", 2.0, 0.2)
    scalar = headline({"name": "T", "kind": "scalar", "mean": 300.0, "ci95": None})
    assert (scalar.reduction, scalar.mean, scalar.ci95) == ("scalar", 300.0, None)
    empty = headline({"name": "v", "kind": "profile", "mean": [None, None], "ci95": None})
    assert (empty.mean, empty.ci95) == (None, None)


def test_no_history_is_one_clear_line(tmp_path: Path) -> None:
    proc = subprocess.run([PYTHON, "-m", "harness", "history", "--root", str(tmp_path)],
                          capture_output=True, text=True, cwd=REPO_ROOT, timeout=60)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1 and "no history yet" in proc.stderr
