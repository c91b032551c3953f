"""Make a run folder consistent with the state the solver will restart from.

The solver restarts from its latest written time (controlDict ``startFrom
latestTime``), but it kept appending monitor rows after that write until it was
stopped. Those rows would be written a second time by the resumed run, so before a
relaunch each monitor CSV is cut back to rows with time <= the restart time, and a
partial last line (the process died mid-write) is dropped. The resumed run then
appends exactly the samples after the restart time: no duplicates and no gaps.

The restart time is the latest time with both parts of a coupled write: the DEM
restart and a complete gas time folder on every rank
(``harness.execution.run_state.latest_written_time``). The solver writes the restart
first (under ``.tmp``, then renamed), then the gas folders, then their completion
markers, so a kill leaves at most one later time half written: a restart without
gas folders, gas folders without markers, or a ``.tmp``. ``startFrom latestTime``
would pick such a time and the solver would stop with a fatal error, so
``discard_incomplete_writes`` removes those parts before the relaunch and says so.
"""

from __future__ import annotations

import os
import shutil
from dataclasses import dataclass
from pathlib import Path

from harness.execution.run_state import (
    PARTIAL_SUFFIX,
    RESTART_DIR,
    RESTART_SUFFIX,
    RunSpec,
    WrittenTime,
    gas_roots,
    written_times,
)

# Two sample times closer than this (relative) are the same time: folder names and
# CSV cells are printed decimals of the same binary value.
TIME_RTOL = 1e-9


@dataclass(frozen=True)
class Truncation:
    path: Path
    kept_rows: int
    dropped_rows: int
    dropped_partial_line: bool


def _row_time(line: str) -> float | None:
    try:
        return float(line.split(",", 1)[0])
    except ValueError:
        return None


def not_after(time: float, restart_time: float) -> bool:
    return time <= restart_time + TIME_RTOL * max(1.0, abs(restart_time))


def truncate_monitor_csv(path: Path, restart_time: float) -> Truncation:
    """Keep the header and the rows with time <= ``restart_time``; drop the rest and
    any partial (unterminated) last line. The file is rewritten atomically."""
    path = Path(path)
    data = path.read_bytes()
    text = data.decode("utf-8", errors="replace")
    lines = text.split("\n")
    # After split, the last element is "" when the file ends with a newline;
    # anything else there is a line the writer did not finish.
    partial = lines.pop() != ""
    kept: list[str] = []
    dropped = 0
    for index, line in enumerate(lines):
        if index == 0 and _row_time(line) is None:
            kept.append(line)  # header
            continue
        t = _row_time(line)
        if t is not None and not_after(t, restart_time):
            kept.append(line)
        else:
            dropped += 1
    new_text = "".join(line + "\n" for line in kept)
    if new_text.encode("utf-8") != data:
        tmp = path.with_name(f".{path.name}.truncate.tmp")
        with open(tmp, "w", encoding="utf-8") as f:
            f.write(new_text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    header = 1 if kept and _row_time(kept[0]) is None else 0
    return Truncation(path, len(kept) - header, dropped, partial)


def truncate_monitors(run_dir: Path, spec: RunSpec, restart_time: float) -> list[Truncation]:
    """Cut every existing monitor CSV of the run back to ``restart_time``."""
    results = []
    for monitor in spec.monitors:
        path = Path(run_dir) / monitor.file
        if path.is_file():
            results.append(truncate_monitor_csv(path, restart_time))
    return results


def _describe(t: WrittenTime) -> str:
    parts = [f"restart {'present' if t.restart else 'missing'}"]
    parts.append(f"gas folder on {t.gas_folders}/{t.n_roots} rank(s), "
                 f"complete on {t.gas_complete}")
    return ", ".join(parts)


def discard_incomplete_writes(run_dir: Path) -> list[str]:
    """Remove every part of a write that a resume cannot start from: all
    ``dem/restart/*.tmp`` files, and the gas folders and restart of each time after
    the restart time that lacks one of its parts. Returns one note per removal (for
    the run log); times up to the restart time are left alone."""
    run_dir = Path(run_dir)
    notes: list[str] = []
    restart_dir = run_dir / RESTART_DIR
    if restart_dir.is_dir():
        for partial in sorted(restart_dir.glob(f"*{PARTIAL_SUFFIX}")):
            partial.unlink()
            notes.append(f"removed unfinished DEM restart {partial.relative_to(run_dir)}")
    times = written_times(run_dir)
    restart_time = max((t.value for t in times if t.resumable), default=0.0)
    for t in times:
        if t.resumable or not_after(t.value, restart_time):
            continue
        removed = []
        for root in gas_roots(run_dir):
            folder = root / t.name
            if folder.is_dir():
                shutil.rmtree(folder)
                removed.append(str(folder.relative_to(run_dir)))
        restart = restart_dir / f"{t.name}{RESTART_SUFFIX}"
        if restart.is_file():
            restart.unlink()
            removed.append(str(restart.relative_to(run_dir)))
        notes.append(f"time {t.name} is incomplete ({_describe(t)}): removed "
                     f"{', '.join(removed)}; resuming from {restart_time:g}")
    return notes
