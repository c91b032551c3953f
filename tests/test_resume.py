"""Resume: SIGKILL a running campaign, rerun it, and get complete, exact monitors."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from standin.runs import expected_sample_times, make_standin_run, monitor_times

from harness.execution.resume import discard_incomplete_writes, truncate_monitor_csv
from harness.execution.run_state import latest_written_time, load_run_state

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


def _write_time(run_dir: Path, name: str, ranks: int = 1, restart: bool = True,
                complete: tuple[int, ...] | None = None) -> None:
    """The on-disk parts of one coupled write (contracts/RUN_FOLDER.md, Restart): the DEM
    restart, the gas folder on each rank and, on the ranks in ``complete`` (default
    all), its completion marker."""
    roots = [run_dir] if ranks == 1 else [run_dir / f"processor{i}" for i in range(ranks)]
    if restart:
        (run_dir / "dem/restart").mkdir(parents=True, exist_ok=True)
        (run_dir / f"dem/restart/{name}.restart").write_text("restart")
    for i, root in enumerate(roots):
        (root / name / "uniform").mkdir(parents=True, exist_ok=True)
        (root / name / "U").write_text("field")
        if complete is None or i in complete:
            (root / name / "uniform/writeComplete").write_text("complete")


def test_latest_written_time_needs_restart_and_complete_gas_folder(tmp_path: Path) -> None:
    assert latest_written_time(tmp_path) == 0.0
    for name in ("0", "constant", "system", "1e-3"):
        (tmp_path / name).mkdir()
    (tmp_path / "7").write_text("a file, not a time folder")
    _write_time(tmp_path, "0.05")
    _write_time(tmp_path, "0.1")
    assert latest_written_time(tmp_path) == 0.1
    _write_time(tmp_path, "0.15", restart=False)  # gas folder without restart (the old write order)
    _write_time(tmp_path, "0.2", complete=())  # killed while the gas fields were written
    (tmp_path / "dem/restart/0.25.restart").write_text("restart")  # killed before the gas folder
    assert latest_written_time(tmp_path) == 0.1


def test_latest_written_time_of_a_decomposed_case_needs_every_rank(tmp_path: Path) -> None:
    _write_time(tmp_path, "0.15", ranks=2)
    _write_time(tmp_path, "0.2", ranks=2, complete=(0,))  # rank 1 killed mid-write
    assert latest_written_time(tmp_path) == 0.15
    _write_time(tmp_path, "0.2", ranks=2)
    assert latest_written_time(tmp_path) == 0.2


def test_discard_incomplete_writes_removes_what_cannot_be_resumed(tmp_path: Path) -> None:
    _write_time(tmp_path, "0.1", ranks=2)
    _write_time(tmp_path, "0.15", ranks=2, restart=False)
    _write_time(tmp_path, "0.2", ranks=2, complete=(0,))
    (tmp_path / "dem/restart/0.25.restart").write_text("restart")
    (tmp_path / "dem/restart/0.3.restart.tmp").write_text("half a restart")
    notes = discard_incomplete_writes(tmp_path)
    assert len(notes) == 4, notes
    assert notes[0] == "removed unfinished DEM restart dem/restart/0.3.restart.tmp"
    assert notes[1].startswith("time 0.15 is incomplete (restart missing, gas folder on 2/2")
    assert "complete on 1" in notes[2] and "processor1/0.2" in notes[2]
    assert notes[3].endswith("removed dem/restart/0.25.restart; resuming from 0.1")
    left = sorted(p.relative_to(tmp_path).as_posix() for p in tmp_path.rglob("*") if p.is_file())
    assert left == ["dem/restart/0.1.restart", "processor0/0.1/U", "processor0/0.1/uniform/writeComplete",
                    "processor1/0.1/U", "processor1/0.1/uniform/writeComplete"]
    assert latest_written_time(tmp_path) == 0.1
    assert discard_incomplete_writes(tmp_path) == []


def test_discard_keeps_incomplete_times_before_the_restart_time(tmp_path: Path) -> None:
    """Only what lies after the restart time can mislead startFrom latestTime."""
    _write_time(tmp_path, "0.1", restart=False)
    _write_time(tmp_path, "0.2")
    assert discard_incomplete_writes(tmp_path) == []
    assert (tmp_path / "0.1/U").is_file()


def _progress(run_dir: Path) -> tuple[float, float]:
    """(latest written time, latest monitor sample) of a run."""
    csv = run_dir / "monitors" / "probe.csv"
    times = monitor_times(csv) if csv.exists() and csv.stat().st_size else []
    return latest_written_time(run_dir), max(times, default=0.0)


@pytest.mark.integration  # SIGKILLs a running stand-in campaign and resumes it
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


def test_time_written_in_the_former_order_counts_as_complete(tmp_path: Path) -> None:
    """A solver older than the marker wrote the gas folder, then the restart: such a
    time is complete when the restart is newer than every file of the folder, so an
    old campaign still resumes from where it was."""
    _write_time(tmp_path, "0.1", ranks=2, restart=False, complete=())
    old = time.time() - 60
    for f in tmp_path.rglob("*"):
        if f.is_file():
            os.utime(f, (old, old))
    (tmp_path / "dem/restart").mkdir(parents=True)
    (tmp_path / "dem/restart/0.1.restart").write_text("restart")
    _write_time(tmp_path, "0.2", ranks=2, complete=())  # current order, killed mid-write
    assert latest_written_time(tmp_path) == 0.1
    assert [n.split(" (")[0] for n in discard_incomplete_writes(tmp_path)] == ["time 0.2 is incomplete"]
