"""Resume: SIGKILL a running campaign, rerun it, and get complete, exact monitors."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from standin.runs import expected_sample_times, make_standin_run, monitor_times

from harness.execution.resume import truncate_monitor_csv
from harness.execution.runfolder import latest_written_time, load_run_state

REPO_ROOT = Path(__file__).resolve().parent.parent


def test_truncate_drops_rows_after_restart_and_partial_line(tmp_path: Path) -> None:
    csv = tmp_path / "probe.csv"
    csv.write_text("time,eps_0\n0.1,0.5\n0.2,0.51\n0.30000000000000004,0.52\n0.4,0.53\n0.5,0.5")
    result = truncate_monitor_csv(csv, restart_time=0.3)
    assert csv.read_text() == "time,eps_0\n0.1,0.5\n0.2,0.51\n0.30000000000000004,0.52\n"
    assert (result.kept_rows, result.dropped_rows, result.dropped_partial_line) == (3, 1, True)
    before = csv.read_bytes()
    truncate_monitor_csv(csv, restart_time=0.3)
    assert csv.read_bytes() == before


def test_truncate_to_zero_keeps_only_the_header(tmp_path: Path) -> None:
    csv = tmp_path / "probe.csv"
    csv.write_text("time,n,mean_temperature\n0.01,10,300\n0.02,10,3")
    truncate_monitor_csv(csv, restart_time=0.0)
    assert csv.read_text() == "time,n,mean_temperature\n"


def test_latest_written_time(tmp_path: Path) -> None:
    assert latest_written_time(tmp_path) == 0.0
    for name in ("0", "0.05", "0.1", "constant", "system", "1e-3"):
        (tmp_path / name).mkdir()
    (tmp_path / "7").write_text("a file, not a time folder")
    assert latest_written_time(tmp_path) == 0.1
    # A decomposed case writes its times only under processor*/.
    for name in ("0", "0.15", "0.2"):
        (tmp_path / "processor0" / name).mkdir(parents=True)
    assert latest_written_time(tmp_path) == 0.2


def _progress(run_dir: Path) -> tuple[float, float]:
    """(latest written time, latest monitor sample) of a run."""
    csv = run_dir / "monitors" / "probe.csv"
    times = monitor_times(csv) if csv.exists() and csv.stat().st_size else []
    return latest_written_time(run_dir), max(times, default=0.0)


def test_sigkill_mid_campaign_then_resume(tmp_path: Path) -> None:
    runs = [make_standin_run(tmp_path, "muller", f"U{i}", end_time=1.0, delta_t=0.01,
                             write_interval=0.1, monitor_intervals={"probe": 0.02, "bed": 0.05},
                             step_sleep=0.02)
            for i in range(3)]
    command = [sys.executable, "-m", "harness", "run", "--tier", "smoke",
               "--campaign", str(tmp_path), "--cores", "2", "--no-progress",
               "--no-calibration"]
    # Its own session, so that the whole group (harness, tasks, solvers) can be killed.
    proc = subprocess.Popen(command, cwd=REPO_ROOT, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 60
    while True:
        assert proc.poll() is None, "the campaign ended before it could be interrupted"
        assert time.monotonic() < deadline, "no run got far enough to interrupt"
        progress = [_progress(r) for r in runs]
        # Mid-way: a time folder written, and samples taken after it.
        if any(0.2 <= written < sample < 0.9 for written, sample in progress):
            break
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    time.sleep(0.3)  # let the killed children be reaped

    at_kill = {r.name: (_progress(r), load_run_state(r)) for r in runs}
    interrupted = [name for name, (_, state) in at_kill.items() if state.state != "finished"]
    assert interrupted, "every run had finished; nothing to resume"
    # The rows after the last write are exactly what resume has to cut away.
    assert any(written < sample for (written, sample), _ in at_kill.values())

    status = subprocess.run([sys.executable, "-m", "harness", "status", "--campaign",
                             str(tmp_path), "--json"], capture_output=True, text=True, check=True)
    shown = {row["run"]: row for row in json.loads(status.stdout)}
    for name, (_, state) in at_kill.items():
        if state.state == "running":  # its task was killed: status must not say running
            row = shown[f"muller/{name}"]
            assert row["state"] == "failed" and row["failure"].startswith("interrupted"), row

    rerun = subprocess.run(command, cwd=REPO_ROOT, capture_output=True, text=True, timeout=90)
    assert rerun.returncode == 0, rerun.stdout + rerun.stderr

    manifest = json.loads((tmp_path / "campaign.json").read_text())
    for run_dir in runs:
        record = manifest["runs"][f"muller/{run_dir.name}"]
        assert record["state"] == "finished", record
        for name, interval in (("probe", 0.02), ("bed", 0.05)):
            times = monitor_times(run_dir / "monitors" / f"{name}.csv")
            assert times == expected_sample_times(1.0, interval), (run_dir.name, name)
        (written, _), state = at_kill[run_dir.name]
        calls = (run_dir / "prepare-calls.txt").read_text().count("prepare")
        if state.prepared:
            assert calls == 1, "prepare steps were run again on resume"
        if run_dir.name in interrupted and written > 0:
            # It continued from its last write instead of starting over.
            log = (run_dir / "log.standinFoam").read_text()
            assert f"startTime {written:.6g}," in log
            assert record["attempts"] == 2
        if run_dir.name not in interrupted:
            assert record["attempts"] == 1
