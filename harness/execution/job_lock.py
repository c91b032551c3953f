"""One job, one owner: the lock of a run folder and the processes of its solver job.

Every command the task starts in a run folder (prepare steps, ``mpirun`` and, through
mpirun's environment, every solver rank) carries ``HARNESS_RUN_FOLDER=<the run folder>``
in its environment. The processes of a run's *job* are the live processes of this
user whose environment holds that entry (read from ``/proc/<pid>/environ``), whatever
their process group or parent: mpirun puts the ranks in process groups of their own,
and a SIGKILL of the harness leaves them re-parented to init.

The lock is ``<run>/harness-lock.json``: the task holds an exclusive ``flock`` on it
for its whole life and writes its pid, host and start time into it. A run folder is
*owned* while that flock is held (a live task) or any process of its job is alive:

- owned by a live task: another ``harness run`` / task / Slurm requeue refuses that run
  in one line naming the live pids (``RunBusy``), other runs go on;
- the flock is free but processes of the job are alive: an orphaned job (its task was
  SIGKILLed). They are stopped (SIGTERM, then SIGKILL) before the folder is resumed,
  with a line saying so;
- the flock is free and nothing is alive: a stale lock file, taken over with a line
  naming its dead holder.

The flock is only as good as the file system's locks (local disks, and NFS with
lockd); the process scan sees this host only.
"""

from __future__ import annotations

import ctypes
import errno
import fcntl
import json
import os
import signal
import socket
import time
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

JOB_ENV = "HARNESS_RUN_FOLDER"
LOCK_FILE = "harness-lock.json"
# SIGTERM to a job, then this long before SIGKILL; then this long for the kernel to reap.
STOP_GRACE_S = 5.0
STOP_WAIT_S = 4.0
# What a second task exits with when the folder is owned (BSD's EX_TEMPFAIL).
BUSY_EXIT = 75

PR_SET_PDEATHSIG = 1


class RunBusy(RuntimeError):
    """The run folder's job is alive and owned by another task."""

    def __init__(self, run_dir: Path, pids: list[int], holder: dict[str, object]) -> None:
        self.run_dir = run_dir
        self.pids = pids
        owner = f"task pid {holder.get('pid')} on {holder.get('host')}, since {holder.get('since')}" \
            if holder.get("pid") else "its task"
        super().__init__(f"{run_dir}: its solver job is alive (pids {', '.join(map(str, pids))}; "
                         f"{owner}); not started again")


def _marker(run_dir: Path) -> bytes:
    return f"{JOB_ENV}={Path(run_dir).resolve()}".encode()


def _alive(pid: int) -> bool:
    """A live, not zombie, process."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] not in ("Z", "X")


def job_processes(run_dir: Path, exclude: Iterable[int] = ()) -> list[int]:
    """The live processes (this user's, readable) whose environment names this run folder."""
    marker = _marker(run_dir)
    skip = {os.getpid(), *exclude}
    found = []
    for entry in os.scandir("/proc"):
        if not entry.name.isdigit() or int(entry.name) in skip:
            continue
        try:
            environ = Path(entry.path, "environ").read_bytes()
        except OSError:
            continue
        if marker in environ.split(b"\0") and _alive(int(entry.name)):
            found.append(int(entry.name))
    return sorted(found)


def job_environment(run_dir: Path, env: dict[str, str]) -> dict[str, str]:
    """``env`` with the run folder's job marker, for every command started in it."""
    return {**env, JOB_ENV: str(Path(run_dir).resolve())}


def die_with_parent() -> None:
    """preexec_fn: SIGTERM to this child when the task that started it dies (even by
    SIGKILL); mpirun then stops its ranks. Linux only; elsewhere a no-op."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0)
    except (OSError, AttributeError):
        return
    if os.getppid() == 1:  # the parent died before prctl: nobody would stop us
        os._exit(1)


def stop_processes(pids: Iterable[int], grace_s: float = STOP_GRACE_S, wait_s: float = STOP_WAIT_S) -> list[int]:
    """SIGTERM each, SIGKILL what is left after ``grace_s``; returns the pids still
    alive ``wait_s`` after that (none, normally)."""
    pids = [p for p in pids if _alive(p)]
    for sig, wait in ((signal.SIGTERM, grace_s), (signal.SIGKILL, wait_s)):
        for pid in pids:
            try:
                os.kill(pid, sig)
            except (ProcessLookupError, PermissionError):
                pass
        deadline = time.monotonic() + wait
        while time.monotonic() < deadline:
            pids = [p for p in pids if _alive(p)]
            if not pids:
                return []
            time.sleep(0.05)
    return [p for p in pids if _alive(p)]


def stop_job(run_dir: Path, grace_s: float = STOP_GRACE_S) -> list[int]:
    """Stop every process of the run folder's job; returns those it found."""
    found = job_processes(run_dir)
    if found:
        stop_processes(found, grace_s)
        # a process the first scan missed (mpirun was still starting a rank)
        late = job_processes(run_dir)
        if late:
            stop_processes(late, 1.0)
            found = sorted({*found, *late})
    return found


def _read_holder(path: Path) -> dict[str, object]:
    try:
        data = json.loads(path.read_text() or "{}")
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def _holder_alive(holder: dict[str, object]) -> bool:
    """The recorded task is alive on this host (its pid still a harness task, not reused)."""
    pid = holder.get("pid")
    if not (isinstance(pid, int) and holder.get("host") == socket.gethostname() and _alive(pid)):
        return False
    try:
        return b"harness.execution.task" in Path(f"/proc/{pid}/cmdline").read_bytes()
    except OSError:
        return False


@dataclass
class RunLock:
    """The held lock of one run folder (release() or process exit frees it)."""

    run_dir: Path
    fd: int
    messages: list[str]

    def release(self) -> None:
        if self.fd >= 0:
            try:
                os.ftruncate(self.fd, 0)
            except OSError:
                pass
            os.close(self.fd)
            self.fd = -1


def probe(run_dir: Path) -> tuple[bool, list[int], dict[str, object]]:
    """(owned by a live task, live pids of its task and job, the holder's record),
    without taking the lock."""
    path = Path(run_dir) / LOCK_FILE
    holder = _read_holder(path)
    owned = False
    if path.exists():
        try:
            fd = os.open(path, os.O_RDONLY)
        except OSError:
            fd = -1
        if fd >= 0:
            try:
                fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
            except OSError as err:
                owned = err.errno in (errno.EWOULDBLOCK, errno.EAGAIN)
            finally:
                os.close(fd)
    owned = owned or _holder_alive(holder)
    pids = job_processes(run_dir)
    pid = holder.get("pid")
    if owned and isinstance(pid, int) and pid not in pids and pid != os.getpid():
        pids = sorted({pid, *pids})
    return owned, pids, holder


def acquire(run_dir: Path) -> RunLock:
    """Take the run folder's lock for this process: RunBusy when a live task holds it;
    an orphaned job is stopped first and a stale lock taken over, each with a message."""
    run_dir = Path(run_dir).resolve()
    path = run_dir / LOCK_FILE
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as err:
        os.close(fd)
        if err.errno not in (errno.EWOULDBLOCK, errno.EAGAIN):
            raise
        holder = _read_holder(path)
        pids = job_processes(run_dir)
        pid = holder.get("pid")
        if isinstance(pid, int) and pid not in pids:
            pids = sorted({pid, *pids})
        raise RunBusy(run_dir, pids, holder) from None
    messages = []
    holder = _read_holder(path)
    if _holder_alive(holder) and holder.get("pid") != os.getpid():
        # a holder that runs without the flock (e.g. an older harness): not ours to take
        os.close(fd)
        raise RunBusy(run_dir, sorted({int(holder["pid"]), *job_processes(run_dir)}), holder)  # type: ignore[call-overload]
    orphans = job_processes(run_dir)
    if orphans:
        left = stop_job(run_dir)
        still = [p for p in left if _alive(p)]
        messages.append(f"{run_dir}: stopped the orphaned solver job of a killed harness "
                        f"(pids {', '.join(map(str, left))}"
                        + (f"; still alive: {', '.join(map(str, still))}" if still else "") + ")")
        if still:
            os.close(fd)
            raise RunBusy(run_dir, still, holder)
    if holder.get("pid"):
        messages.append(f"{run_dir}: took over the lock of task pid {holder.get('pid')} on "
                        f"{holder.get('host')} (since {holder.get('since')}): its holders are all dead")
    record = {"pid": os.getpid(), "host": socket.gethostname(),
              "since": time.strftime("%Y-%m-%dT%H:%M:%S%z")}
    os.ftruncate(fd, 0)
    os.pwrite(fd, (json.dumps(record) + "\n").encode(), 0)
    os.fsync(fd)
    return RunLock(run_dir, fd, messages)
