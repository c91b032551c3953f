"""One job, one owner (issue 22): the run-folder lock and the processes of a solver job.

Fast tests use `sleep` processes started by the test itself, marked with the run
folder in their environment as the task marks mpirun and its ranks. The integration
test runs the real coupled solver on 2 ranks (the small collapsing bed of
test_restart_solver.py, run longer) and signals only processes it started or found
by their own run folder's marker.
"""

from __future__ import annotations

import dataclasses
import json
import os
import re
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from fixtures.built import require_built

from harness.execution import job_lock, segments
from harness.execution.run_state import latest_written_time, load_run_state

REPO_ROOT = Path(__file__).resolve().parent.parent


def _marked_sleep(run_dir: Path, seconds: int = 300) -> subprocess.Popen[bytes]:
    env = job_lock.job_environment(run_dir, dict(os.environ))
    return subprocess.Popen(["sleep", str(seconds)], env=env, start_new_session=True)


def _cleanup(*procs: subprocess.Popen[bytes]) -> None:
    for p in procs:
        if p.poll() is None:
            p.kill()
        p.wait()


def test_job_processes_are_found_by_their_run_folder(tmp_path: Path) -> None:
    mine, other = tmp_path / "a", tmp_path / "b"
    mine.mkdir()
    other.mkdir()
    p, q = _marked_sleep(mine), _marked_sleep(other)
    try:
        assert job_lock.job_processes(mine) == [p.pid]
        assert job_lock.job_processes(other) == [q.pid]
    finally:
        _cleanup(p, q)
    assert job_lock.job_processes(mine) == []


HOLD = """
import sys, time
from harness.execution import job_lock
lock = job_lock.acquire(sys.argv[1])
print("held", flush=True)
time.sleep(300)
"""


def test_a_live_holder_refuses_a_second_owner_naming_the_pids(tmp_path: Path) -> None:
    holder = subprocess.Popen([sys.executable, "-c", HOLD, str(tmp_path)], cwd=REPO_ROOT,
                              stdout=subprocess.PIPE, start_new_session=True)
    assert holder.stdout is not None and holder.stdout.readline().strip() == b"held"
    rank = _marked_sleep(tmp_path)  # after: a marked process with no lock holder is an orphan
    try:
        time.sleep(0.2)
        with pytest.raises(job_lock.RunBusy) as info:
            job_lock.acquire(tmp_path)
        line = str(info.value)
        assert "\n" not in line and str(holder.pid) in line and str(rank.pid) in line, line
        owned, pids, _ = job_lock.probe(tmp_path)
        assert owned and holder.pid in pids and rank.pid in pids
        assert rank.poll() is None  # a live owner's job is not touched
    finally:
        _cleanup(holder, rank)


def test_an_orphaned_job_is_stopped_and_the_lock_taken_over(tmp_path: Path) -> None:
    (tmp_path / job_lock.LOCK_FILE).write_text(json.dumps(
        {"pid": 2 ** 22 - 7, "host": socket.gethostname(), "since": "2026-12-24T00:00:00+0000"}))
    orphan = _marked_sleep(tmp_path)
    lock = job_lock.acquire(tmp_path)
    try:
        assert orphan.wait(10) == -signal.SIGTERM
        assert any(f"orphaned solver job" in m and str(orphan.pid) in m for m in lock.messages), lock.messages
        assert any("took over the lock" in m and "all dead" in m for m in lock.messages), lock.messages
        assert json.loads((tmp_path / job_lock.LOCK_FILE).read_text())["pid"] == os.getpid()
    finally:
        lock.release()
        _cleanup(orphan)
    # released cleanly: the next owner takes it without a word
    again = job_lock.acquire(tmp_path)
    assert again.messages == []
    again.release()


def test_stop_processes_kills_what_ignores_sigterm(tmp_path: Path) -> None:
    stubborn = subprocess.Popen([sys.executable, "-c",
                                 "import signal, time; signal.signal(signal.SIGTERM, signal.SIG_IGN); "
                                 "print('ready', flush=True); time.sleep(300)"],
                                env=job_lock.job_environment(tmp_path, dict(os.environ)),
                                stdout=subprocess.PIPE, start_new_session=True)
    assert stubborn.stdout is not None and stubborn.stdout.readline().strip() == b"ready"
    t0 = time.monotonic()
    assert job_lock.stop_job(tmp_path, grace_s=1.0) == [stubborn.pid]
    assert stubborn.wait(5) == -signal.SIGKILL and time.monotonic() - t0 < 5


# --- the real solver on 2 ranks -----------------------------------------------------------


def _solver_folder(campaign: Path) -> Path:
    require_built("cfdDemFoam")
    import test_restart_solver as rs
    from harness.verification.verification_case import write_run_folder

    case = dataclasses.replace(rs._bed(2, rs.GAS_MONITORS), end_time=END_TIME)
    folder = write_run_folder(campaign / "bed" / "r2", case, "bed")
    return folder


# The signalled attempts run a folder whose end is far away (40,000 gas steps), so that
# no attempt can reach it before its signal on any machine (on the quiet 2-core machine
# this bed steps about every 10 ms: an end of 0.1 s was reached within the 1 s a SIGINT
# takes to stop the job); before the last resume the test moves the end to two writes
# past the latest one, as a user shortens a run.
END_TIME = 10.0
WRITES_AFTER_THE_LAST_KILL = 2
RANKS = "cfdDemFoam"


def _names(pids: list[int]) -> dict[int, str]:
    out = {}
    for pid in pids:
        try:
            out[pid] = Path(f"/proc/{pid}/comm").read_text().strip()
        except OSError:
            pass
    return out


def _task(run_dir: Path) -> list[str]:
    return [sys.executable, "-m", "harness.execution.task", str(run_dir),
            "--campaign", str(run_dir.parent.parent)]


def _ignore_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _start_task(run_dir: Path) -> subprocess.Popen[bytes]:
    """The task as a runner started in the background (`&`, nohup, CI) starts it: with
    SIGINT ignored, which it inherits; a SIGINT must stop it all the same."""
    return subprocess.Popen(_task(run_dir),
                            cwd=REPO_ROOT, start_new_session=True, preexec_fn=_ignore_sigint,  # noqa: PLW1509
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)


def _wait_for_ranks(run_dir: Path, timeout: float = 300, task: subprocess.Popen[bytes] | None = None) -> dict[int, str]:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        names = _names(job_lock.job_processes(run_dir))
        if list(names.values()).count(RANKS) == 2:
            return names
        if task is not None and task.poll() is not None:  # the task ended before its ranks started: say why
            out, err = task.communicate()
            raise AssertionError(f"the task exited {task.returncode} before 2 ranks started: "
                                 f"{err.decode(errors='replace')[-2000:]} {out.decode(errors='replace')[-1000:]}")
        time.sleep(0.2)
    raise AssertionError(f"2 ranks never started: {names}")


def _wait_for_a_new_write(run_dir: Path, timeout: float = 600) -> None:
    """Until the solver has written a time beyond the one it resumed from."""
    start = latest_written_time(run_dir)
    deadline = time.monotonic() + timeout
    while latest_written_time(run_dir) <= start:
        assert time.monotonic() < deadline, "no new write"
        time.sleep(0.2)


def _end_two_writes_later(run_dir: Path) -> float:
    """Set controlDict's endTime to two writes past the latest complete write.

    Call only with no live rank that could write (the resumed run reads the value)."""
    import test_restart_solver as rs

    end = round(latest_written_time(run_dir) + WRITES_AFTER_THE_LAST_KILL * rs.WRITE_INTERVAL, 9)
    control = run_dir / "system" / "controlDict"
    text, n = re.subn(r"^(endTime\s+)[^;]+;", rf"\g<1>{end!r};", control.read_text(), flags=re.M)
    assert n == 1, control
    control.write_text(text)
    return end


def _stop_ranks(run_dir: Path) -> list[int]:
    """SIGSTOP the live ranks of the folder's job (they are left for `harness run` to stop)."""
    ranks = [p for p, n in _names(job_lock.job_processes(run_dir)).items() if n == RANKS]
    for pid in ranks:
        os.kill(pid, signal.SIGSTOP)
    return ranks


def _seconds_until_gone(run_dir: Path, limit: float = 30) -> float:
    t0 = time.monotonic()
    while job_lock.job_processes(run_dir) and time.monotonic() - t0 < limit:
        time.sleep(0.05)
    return time.monotonic() - t0


MEASURED: dict[str, float] = {}


@pytest.mark.integration
@pytest.mark.timeout(2400)
def test_real_solver_one_job_one_owner(tmp_path: Path) -> None:
    campaign = tmp_path / "campaign"
    run_dir = _solver_folder(campaign)
    from harness.execution.local import prepare_manifest

    prepare_manifest(campaign, "smoke", [run_dir])
    harness_run = [sys.executable, "-m", "harness", "run", "--campaign", str(campaign),
                   "--no-calibration", "--no-progress"]

    # 1. a second task and a second `harness run` on a live folder refuse it in one line
    first = _start_task(run_dir)
    try:
        job = _wait_for_ranks(run_dir, task=first)
        second = subprocess.run(_task(run_dir), cwd=REPO_ROOT, capture_output=True, text=True, timeout=60)
        assert second.returncode == job_lock.BUSY_EXIT, second.stderr
        line = second.stderr.strip()
        assert "\n" not in line and "alive" in line, line
        assert all(str(pid) in line for pid, name in job.items() if name == RANKS), (line, job)
        assert load_run_state(run_dir).pid == first.pid  # the refused task wrote nothing
        again = subprocess.run(harness_run, cwd=REPO_ROOT, capture_output=True, text=True, timeout=120)
        assert again.returncode == 1 and "alive" in again.stderr and "skipped" in again.stderr, again.stderr
        assert first.poll() is None and set(job) <= set(job_lock.job_processes(run_dir))

        # 2. SIGTERM (Slurm's time limit, `kill`): mpirun and both ranks gone within 10 s
        os.kill(first.pid, signal.SIGTERM)
        MEASURED["SIGTERM"] = _seconds_until_gone(run_dir)
        first.wait(30)
    finally:
        _cleanup(first)
    assert MEASURED["SIGTERM"] < 10, MEASURED
    assert load_run_state(run_dir).failure == "interrupted by SIGTERM"

    # 3. SIGINT (Ctrl-C) the same
    first = _start_task(run_dir)
    try:
        _wait_for_ranks(run_dir, task=first)
        os.kill(first.pid, signal.SIGINT)
        MEASURED["SIGINT"] = _seconds_until_gone(run_dir)
        first.wait(30)
    finally:
        _cleanup(first)
    assert MEASURED["SIGINT"] < 10, MEASURED

    # 4. SIGKILL of the task (the OOM killer, kill -9 of the harness): the job stops by itself
    first = _start_task(run_dir)
    try:
        _wait_for_ranks(run_dir, task=first)
        _wait_for_a_new_write(run_dir)
        os.kill(first.pid, signal.SIGKILL)
        MEASURED["SIGKILL task, job stops by itself"] = _seconds_until_gone(run_dir)
    finally:
        _cleanup(first)
    assert MEASURED["SIGKILL task, job stops by itself"] < 10, MEASURED

    # 5. SIGKILL of the task and mpirun at once: the ranks are orphans; the next
    #    `harness run` stops them before it resumes the folder, and says so
    first = _start_task(run_dir)
    try:
        _wait_for_ranks(run_dir, task=first)
        _wait_for_a_new_write(run_dir)
        job = _names(job_lock.job_processes(run_dir))
        for pid in [first.pid, *(p for p, n in job.items() if n != RANKS)]:
            os.kill(pid, signal.SIGKILL)
    finally:
        _cleanup(first)
    time.sleep(1.0)
    orphans = [p for p, n in _names(job_lock.job_processes(run_dir)).items() if n == RANKS]
    # Measured: both ranks outlive mpirun by a few seconds, then abort by themselves
    # (their daemon is gone). Either way is allowed; what is left after 15 s must be
    # stopped by the next `harness run` (the fast test above covers that path).
    MEASURED["orphan ranks 1 s after SIGKILL of task+mpirun"] = len(orphans)
    MEASURED["orphans gone by themselves after s"] = 1.0 + _seconds_until_gone(run_dir, limit=15)
    orphans = _stop_ranks(run_dir)  # none, unless they outlived 15 s: then frozen so that they write no more
    end_time = _end_two_writes_later(run_dir)
    print("measured so far:", MEASURED, "orphan ranks left:", orphans, flush=True)
    resumed = subprocess.run(harness_run, cwd=REPO_ROOT, capture_output=True, text=True, timeout=900)
    assert resumed.returncode == 0, resumed.stdout + resumed.stderr
    if orphans:
        assert "orphaned solver job" in resumed.stderr and all(str(p) in resumed.stderr for p in orphans), \
            resumed.stderr
    assert "took over the lock" in resumed.stderr, resumed.stderr
    print("resumed run said:", resumed.stderr.strip().splitlines()[:4], flush=True)
    assert load_run_state(run_dir).state == "finished"
    assert job_lock.job_processes(run_dir) == []
    print("measured:", MEASURED)
    _check_the_whole_cost(run_dir, end_time)


def _check_the_whole_cost(run_dir: Path, end_time: float) -> None:
    """The same real kill-and-resume: cpu_time.json and timing.json add up all 5
    segments, each from the source it left (issue 22, "The whole cost of a run")."""
    from harness.execution import segments

    ledger = json.loads((run_dir / "cpu_time.json").read_text())
    timing = json.loads((run_dir / "timing.json").read_text())
    by = {s["attempt"]: s for s in ledger["segments"]}
    assert sorted(by) == [1, 2, 3, 4, 5], ledger
    assert [by[a]["wall_source"] for a in (1, 2)] == ["harness", "harness"]  # SIGTERM, SIGINT
    assert [by[a]["cpu_source"] for a in (1, 2)] == ["harness", "harness"]
    for a in (3, 4):  # killed with their task: from the log
        assert by[a]["wall_source"] == "log" and by[a]["cpu_source"].startswith("log"), by[a]
        # the log's ClockTime is whole seconds: a segment killed within its first second reads 0
        assert by[a]["wall_s"] >= 0 and by[a]["cpu_s"] > 0 and by[a]["gas_steps"] > 0, by[a]
    assert by[5]["wall_source"] == "timing.json" and by[5]["cpu_source"] == "harness"
    total = sum(s["wall_s"] for s in ledger["segments"])
    assert ledger["wall_s"] == pytest.approx(total, abs=1e-3)
    assert timing["wall_time_s"] == pytest.approx(total, abs=1e-3)
    assert timing["wall_time_s"] > timing["last_segment"]["wall_time_s"]
    assert ledger["cpu_s"] == pytest.approx(sum(s["cpu_s"] for s in ledger["segments"]), abs=1e-3)
    # the kept steps of all segments are the run's steps from 0 to the end, each once
    kept: list[float] = []
    log_segments = {s.attempt: s for s in segments.parse_log(run_dir / "log.cfdDemFoam")}
    for a in sorted(by):
        seg = log_segments.get(a)
        if seg is not None:
            kept += seg.times[:by[a]["gas_steps_kept"]]
    assert kept == sorted(set(kept)) and kept[-1] == pytest.approx(end_time), kept
    assert timing["n_gas_steps_kept"] == len(kept) <= timing["n_gas_steps"]
    MEASURED["segments wall s"] = [by[a]["wall_s"] for a in sorted(by)]  # type: ignore[assignment]
    print("whole cost:", {"wall_time_s": timing["wall_time_s"], "last segment": timing["last_segment"]["wall_time_s"],
                          "cpu_s": ledger["cpu_s"], "steps run": timing["n_gas_steps"], "kept": len(kept)})


def _parent(pid: int) -> int:
    return int(Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[1])


@pytest.mark.integration
@pytest.mark.timeout(2400)
def test_real_orphaned_ranks_are_stopped_by_the_next_harness_run(tmp_path: Path) -> None:
    """The orphan path with the real solver's ranks (issue 22, "One job, one owner").

    Normally nothing is left to stop: a SIGKILL of the task sends mpirun its parent-death
    SIGTERM and mpirun stops its ranks (test above). To leave live ranks behind, the test
    makes that signal unable to act: it stops mpirun (SIGSTOP, as a debugger, a Ctrl-Z of
    the job or a hung mpirun holds it) and then SIGKILLs the task. The kernel still
    delivers mpirun's SIGTERM, but a stopped process does not act on it: mpirun and both
    ranks stay alive, the ranks re-parented to nobody who will stop them. Then `harness
    run` on the campaign must stop exactly those processes (found by the run folder's
    marker in their environment, never by name) before it resumes the folder from its
    last write, and leave every other process alone: here a process marked with another
    run folder and an unmarked one, both started by the test."""
    campaign = tmp_path / "campaign"
    run_dir = _solver_folder(campaign)
    from harness.execution.local import prepare_manifest

    prepare_manifest(campaign, "smoke", [run_dir])
    other = tmp_path / "other-run"
    other.mkdir()
    # outlive the test (it takes 10 min on the loaded machine), so that a stop would show
    bystanders = [_marked_sleep(other, 7200), subprocess.Popen(["sleep", "7200"], start_new_session=True)]
    first = _start_task(run_dir)
    job: dict[int, str] = {}
    try:
        _wait_for_ranks(run_dir, task=first)
        _wait_for_a_new_write(run_dir)
        resume_from = latest_written_time(run_dir)
        job = _names(job_lock.job_processes(run_dir))
        mpirun = [p for p in job if _parent(p) == first.pid]
        ranks = [p for p, n in job.items() if n == RANKS]
        assert len(mpirun) == 1 and len(ranks) == 2, job
        os.kill(mpirun[0], signal.SIGSTOP)
        os.kill(first.pid, signal.SIGKILL)
        first.wait(30)
        time.sleep(5.0)  # longer than the 1-2 s orphaned ranks took to stop by themselves
        alive = set(job_lock.job_processes(run_dir))
        assert set(mpirun + ranks) <= alive, (job, alive)  # real orphans, still alive
        _stop_ranks(run_dir)  # frozen (still alive, still marked) so that the end can be moved
        end_time = _end_two_writes_later(run_dir)
        resume_from = max(resume_from, latest_written_time(run_dir))
        MEASURED["orphans alive 5 s after SIGKILL of the task, mpirun stopped"] = len(alive)
        resumed = subprocess.run([sys.executable, "-m", "harness", "run", "--campaign", str(campaign),
                                  "--no-calibration", "--no-progress"],
                                 cwd=REPO_ROOT, capture_output=True, text=True, timeout=1800)
        assert resumed.returncode == 0, resumed.stdout + resumed.stderr
        said = [line for line in resumed.stderr.splitlines() if "orphaned solver job" in line]
        assert len(said) == 1 and all(str(p) in said[0] for p in [*mpirun, *ranks]), resumed.stderr
        print("harness run said:", said[0], flush=True)
        assert not any(job_lock._alive(p) for p in [*mpirun, *ranks])  # noqa: SLF001 - the module's own liveness test
        assert all(b.poll() is None for b in bystanders)  # only the job's own processes were stopped
        # `harness run` stopped them itself (LocalRunner.run takes each folder's lock
        # first), so the line is in its stderr (above), not in the solver log
        starts = [s.restart_time for s in segments.parse_log(run_dir / "log.cfdDemFoam")]
        # resumed from a write of the orphaned job (the ranks may have written more before they were stopped)
        assert starts[-1] is not None and starts[-1] >= resume_from > 0, starts
        assert load_run_state(run_dir).state == "finished"
        assert latest_written_time(run_dir) == pytest.approx(end_time)
        assert job_lock.job_processes(run_dir) == []
    finally:
        for pid in job:  # only what this test recorded, should an assertion have stopped it early
            if job_lock._alive(pid):  # noqa: SLF001
                os.kill(pid, signal.SIGKILL)
        _cleanup(first, *bystanders)
