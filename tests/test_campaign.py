"""The campaign manifest: provenance it records, atomic writes, locked updates."""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

from harness.execution.campaign_manifest import (
    RunState,
    atomic_write_json,
    load_manifest,
    new_manifest,
    update_manifest,
    update_run,
)

REPO_ROOT = Path(__file__).resolve().parent.parent


def test_manifest_records_provenance(tmp_path: Path) -> None:
    manifest = new_manifest("nightly", REPO_ROOT)
    head = subprocess.run(["git", "-C", str(REPO_ROOT), "rev-parse", "HEAD"],
                          capture_output=True, text=True, check=True).stdout.strip()
    assert manifest.git.commit == head and isinstance(manifest.git.dirty, bool)
    for pkg in ("openfoam", "liggghts", "openmpi-bin"):
        version = subprocess.run(["dpkg-query", "-W", "-f=${Version}", pkg],
                                 capture_output=True, text=True).stdout.strip() or None
        assert manifest.versions[pkg] == version
    assert manifest.versions["openfoam"] is not None  # the toolchain is installed here
    assert manifest.host == socket.gethostname() and manifest.cores == os.cpu_count()
    update_manifest(tmp_path, lambda _: manifest)
    assert load_manifest(tmp_path) == manifest
    data = json.loads((tmp_path / "campaign.json").read_text())
    assert data["tier"] == "nightly" and data["schema"] == 1 and data["runs"] == {}


def test_git_info_outside_a_repository(tmp_path: Path) -> None:
    manifest = new_manifest("smoke", tmp_path)
    assert manifest.git.commit is None and manifest.git.dirty is None


# A writer that rewrites a growing manifest as fast as it can, until killed.
WRITER = """
import sys
from pathlib import Path
from harness.execution.campaign_manifest import atomic_write_json
path = Path(sys.argv[1])
i = 0
while True:
    i += 1
    atomic_write_json(path, {"i": i, "runs": {f"case/run{k}": {"log_tail": "x" * 200}
                                             for k in range(i % 300)}})
    if i == 20:
        Path(sys.argv[2]).touch()
"""


def test_atomic_write_survives_sigkill(tmp_path: Path) -> None:
    path = tmp_path / "campaign.json"
    counts = []
    for attempt in range(6):
        ready = tmp_path / f"ready{attempt}"
        proc = subprocess.Popen([sys.executable, "-c", WRITER, str(path), str(ready)])
        deadline = time.monotonic() + 120  # a hang guard, generous for a loaded machine
        while not ready.exists():
            assert proc.poll() is None, "writer died on its own"
            assert time.monotonic() < deadline
            time.sleep(0.01)
        time.sleep(0.05 + 0.07 * attempt)  # kill at different points of the write cycle
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        data = json.loads(path.read_text())  # never truncated: this must parse
        assert len(data["runs"]) == data["i"] % 300
        counts.append(data["i"])
    # Each kill came after the 20th write, so the file parsed is one of the later
    # rewrites. (Not asserted: that later kills saw more writes; under load a
    # writer may get less CPU in a longer sleep, so that is a timing claim.)
    assert all(count >= 20 for count in counts), counts


UPDATER = """
import sys
from pathlib import Path
from harness.execution.campaign_manifest import update_run
campaign, prefix = Path(sys.argv[1]), sys.argv[2]
for k in range(40):
    update_run(campaign, f"{prefix}/r{k}", case=prefix, run_id=f"r{k}", state="running")
"""


def test_concurrent_updates_lose_nothing(tmp_path: Path) -> None:
    update_manifest(tmp_path, lambda _: new_manifest("smoke", REPO_ROOT))
    procs = [subprocess.Popen([sys.executable, "-c", UPDATER, str(tmp_path), name])
             for name in ("a", "b")]
    assert [p.wait(timeout=120) for p in procs] == [0, 0]
    manifest = load_manifest(tmp_path)
    assert manifest is not None and len(manifest.runs) == 80
    assert all(r.state == RunState.running for r in manifest.runs.values())
    update_run(tmp_path, "a/r0", state="finished", wall_time_s=1.5, exit_status=0)
    record = load_manifest(tmp_path).runs["a/r0"]  # type: ignore[union-attr]
    assert (record.state, record.wall_time_s, record.run_id) == (RunState.finished, 1.5, "r0")


def test_atomic_write_leaves_no_temp_files(tmp_path: Path) -> None:
    atomic_write_json(tmp_path / "x.json", {"a": 1})
    atomic_write_json(tmp_path / "x.json", {"a": 2})
    assert [p.name for p in tmp_path.iterdir()] == ["x.json"]
    assert json.loads((tmp_path / "x.json").read_text()) == {"a": 2}


# harness-run.json and the campaign.json record of one run of a real nightly campaign
# (2026-12-16, commit 26c28b2), as the models wrote them before they shared LastAttempt
STATE_FILE_TEXT = """{
  "schema": 1,
  "prepared": true,
  "prepared_at": "2026-12-16T19:29:00+00:00",
  "state": "finished",
  "attempts": 1,
  "host": "vm",
  "pid": 6557,
  "started": "2026-12-16T19:28:57+00:00",
  "ended": "2026-12-16T19:41:56+00:00",
  "wall_time_s": 778.8741255269997,
  "exit_status": 0,
  "failure": null,
  "log_tail": null
}
"""
MANIFEST_TEXT = """{
  "schema": 1,
  "tier": "nightly",
  "git": {
    "commit": "26c28b267c90c83416b9a7293952b358e469e50d",
    "dirty": false
  },
  "versions": {
    "openfoam": "1912.200626-1+b1",
    "liggghts": "3.8.0+repack1-9+b2",
    "openmpi-bin": "4.1.4-3+b1"
  },
  "host": "vm",
  "cores": 2,
  "started": "2026-12-16T19:27:43+00:00",
  "ended": "2026-12-16T20:25:16+00:00",
  "runs": {
    "goldschmidt/X1_0.25_seed1": {
      "case": "goldschmidt",
      "run_id": "X1_0.25_seed1",
      "np": 1,
      "state": "finished",
      "attempts": 1,
      "host": "vm",
      "started": "2026-12-16T19:28:57+00:00",
      "ended": "2026-12-16T19:41:56+00:00",
      "wall_time_s": 778.874,
      "exit_status": 0,
      "failure": null,
      "log_tail": null,
      "job_id": null
    }
  },
  "submissions": []
}
"""


def test_state_file_and_run_record_keep_their_files_byte_for_byte(tmp_path: Path) -> None:
    """RunStateFile and RunRecord share the last attempt's fields (LastAttempt); each
    file keeps its keys and their order: read and written again, it is unchanged."""
    from harness.execution.campaign_manifest import ATTEMPT_FIELDS, LastAttempt, RunRecord
    from harness.execution.run_state import RunStateFile, load_run_state, save_run_state

    run = tmp_path / "goldschmidt" / "X1_0.25_seed1"
    run.mkdir(parents=True)
    (run / "harness-run.json").write_text(STATE_FILE_TEXT)
    (tmp_path / "campaign.json").write_text(MANIFEST_TEXT)
    state = load_run_state(run)
    save_run_state(run, state)
    update_manifest(tmp_path, lambda m: m)
    assert (run / "harness-run.json").read_text() == STATE_FILE_TEXT
    assert (tmp_path / "campaign.json").read_text() == MANIFEST_TEXT
    # one definition: the nine shared fields come from LastAttempt in both models
    assert len(ATTEMPT_FIELDS) == 9 and issubclass(RunStateFile, LastAttempt) and issubclass(RunRecord, LastAttempt)
    for model in (RunStateFile, RunRecord):
        assert not set(model.__dict__.get("__annotations__", {})) & set(ATTEMPT_FIELDS), model
    # the task copies the shared fields of the state into the record
    record = load_manifest(tmp_path).runs["goldschmidt/X1_0.25_seed1"]  # type: ignore[union-attr]
    assert {k: v for k, v in state.last_attempt().items() if k != "wall_time_s"} == \
        {k: v for k, v in record.last_attempt().items() if k != "wall_time_s"}
