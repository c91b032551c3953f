"""A full disk is a clear failure, not a corrupt run (issue 22).

When the file system of a run folder fills up, the solver's writes fail (measured on a
full tmpfs: OpenFOAM's stream check stops it at the gas field it cannot write, "FOAM
FATAL IO ERROR: error in IOstream .../0.05/U", with no word of the disk), and so do the
harness's own: its state files, the campaign manifest, even the solver log that would
carry the solver's message. So the task

- keeps a *reserve* in each run folder while it runs (``harness-reserve``: a file of
  ``RESERVE_BYTES`` real blocks, written at the start of every attempt), and deletes it
  when the disk is full, so that the failure, the state files and the campaign manifest
  can still be written;
- says what happened in one line naming the file system (its mount point, type, size
  and what is free: :func:`full_disk_line`), whether the solver's message reached the
  log or not (the free space is read with ``statvfs`` after the solver stopped).

What a full disk leaves is resumable like a kill: the last complete write time keeps
its restart and gas folders, the incomplete later time has no ``writeComplete`` marker
and is removed by the resume (harness/execution/resume.py).
"""

from __future__ import annotations

import errno
import os
from dataclasses import dataclass
from pathlib import Path

RESERVE_FILE = "harness-reserve"
# Room for harness-run.json (with its 30 log lines), cpu_time.json, timing.json and a
# campaign manifest, each written next to its old copy (atomic_write_json): a few kB
# each for the campaigns of this repository; 256 kB leaves a wide margin.
RESERVE_BYTES = 256 * 1024
# After a failed solve, less free space than this on the run folder's file system is a
# full disk (a failed write leaves at most the blocks it could not fill: a few kB).
FULL_BELOW_BYTES = 1024 * 1024
NO_SPACE = "No space left on device"  # strerror(ENOSPC), what the solver prints
NO_SPACE_ERRNOS = (errno.ENOSPC, errno.EDQUOT)


@dataclass(frozen=True)
class Space:
    mount_point: str
    fstype: str
    total_bytes: int
    free_bytes: int  # what this user may still write (root may use the reserved blocks)


def _mount_of(path: Path) -> tuple[str, str]:
    """(mount point, file system type) of ``path``: the longest mount point in
    /proc/self/mountinfo that contains it (Linux); else the first ancestor that is a mount."""
    path = path.resolve()
    best, fstype = "", "?"
    try:
        for line in Path("/proc/self/mountinfo").read_text().splitlines():
            fields = line.split()
            sep = fields.index("-")
            point = fields[4].replace("\\040", " ")
            inside = str(path) == point or str(path).startswith(point.rstrip("/") + "/")
            if inside and len(point) >= len(best):
                best, fstype = point, fields[sep + 1]
    except (OSError, ValueError, IndexError):
        best = ""
    if best:
        return best, fstype
    p = path
    while not os.path.ismount(p) and p != p.parent:
        p = p.parent
    return str(p), fstype


def space(path: Path) -> Space:
    """The file system of ``path``: mount point, type, size and free bytes."""
    st = os.statvfs(path)
    free_blocks = st.f_bfree if os.geteuid() == 0 else st.f_bavail
    point, fstype = _mount_of(Path(path))
    return Space(point, fstype, st.f_blocks * st.f_frsize, free_blocks * st.f_frsize)


def _size(n: int) -> str:
    for unit, factor in (("GiB", 1 << 30), ("MiB", 1 << 20), ("kiB", 1 << 10)):
        if n >= factor:
            return f"{n / factor:.1f} {unit}"
    return f"{n} B"


def is_full(path: Path) -> bool:
    """The file system of ``path`` has (almost) nothing left to write."""
    try:
        return space(path).free_bytes < FULL_BELOW_BYTES
    except OSError:
        return False


def is_no_space(err: BaseException) -> bool:
    return isinstance(err, OSError) and err.errno in NO_SPACE_ERRNOS


def full_disk_line(path: Path, resume_from: float | None) -> str:
    """One line: which disk is full, how full, what is kept and what to do."""
    try:
        s = space(path)
        disk = f"{s.mount_point} ({s.fstype}, {_size(s.total_bytes)}) has {_size(s.free_bytes)} free"
    except OSError as err:
        disk = f"the file system of {path} ({err.strerror})"
    kept = (f"its last complete write t = {resume_from:g} s is kept" if resume_from
            else "no write was complete, it restarts from t = 0")
    return f"disk full: {disk}; {kept}: free space there and run again to resume"


def write_reserve(run_dir: Path) -> bool:
    """(Re)write the reserve file with real blocks; False when the disk has no room for it."""
    path = Path(run_dir) / RESERVE_FILE
    try:
        with open(path, "wb") as f:
            f.write(b"\0" * RESERVE_BYTES)  # zeros written, not a sparse file: blocks are taken
            f.flush()
            os.fsync(f.fileno())
        return True
    except OSError:
        release_reserve(run_dir)
        return False


def release_reserve(run_dir: Path) -> bool:
    """Delete the reserve (its blocks become free); True when there was one."""
    try:
        (Path(run_dir) / RESERVE_FILE).unlink()
        return True
    except FileNotFoundError:
        return False
