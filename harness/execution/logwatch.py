"""Reading a solver log as it grows: simulated time and signs of divergence.

OpenFOAM prints ``Time = <t>`` at the start of every time step and
``Courant Number mean: <a> max: <b>`` before it. A run has diverged when a number
in the log is NaN (``nan``, ``-nan``, ``NaN``), when the maximum Courant number
blows up (far above the maxCo of 0.9 the controlDict asks for), or when OpenFOAM
stops with ``FOAM FATAL ERROR`` / ``FOAM FATAL IO ERROR``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

# Anchored at the line start so that "ExecutionTime = 1.2 s" does not match.
TIME_LINE = re.compile(r"^Time = ([-+0-9.eE]+)\s*$")
COURANT_LINE = re.compile(r"Courant Number mean: (\S+) max: (\S+)")
NAN_WORD = re.compile(r"(?<![A-Za-z0-9_])[-+]?nan(?![A-Za-z0-9_])", re.IGNORECASE)
FATAL = re.compile(r"FOAM FATAL (IO )?ERROR|FOAM aborting")

# A max Courant number this far above the target means the step control lost the
# flow; a healthy run stays near maxCo = 0.9.
COURANT_BLOWUP = 100.0


def divergence_in_line(line: str, courant_limit: float = COURANT_BLOWUP) -> str | None:
    """Why this log line shows a diverged or crashed solver, or None."""
    if FATAL.search(line):
        return f"solver error: {line.strip()}"
    courant = COURANT_LINE.search(line)
    if courant is not None:
        try:
            max_co = float(courant.group(2))
        except ValueError:
            max_co = float("nan")
        if not max_co <= courant_limit:  # also true for nan
            return f"Courant number blow-up (max {courant.group(2)} > {courant_limit:g})"
    if NAN_WORD.search(line):
        return f"NaN in solver output: {line.strip()}"
    return None


def time_in_line(line: str) -> float | None:
    match = TIME_LINE.match(line.strip())
    if match is None:
        return None
    try:
        return float(match.group(1))
    except ValueError:
        return None


@dataclass
class LogWatcher:
    """Follows one log file from a byte offset; call ``poll()`` repeatedly."""

    path: Path
    offset: int = 0
    courant_limit: float = COURANT_BLOWUP
    sim_time: float | None = None
    divergence: str | None = None
    _pending: str = field(default="", repr=False)

    def poll(self) -> None:
        """Read what was appended since the last call (whole lines only)."""
        try:
            with open(self.path, "rb") as f:
                f.seek(self.offset)
                chunk = f.read()
        except FileNotFoundError:
            return
        if not chunk:
            return
        self.offset += len(chunk)
        text = self._pending + chunk.decode("utf-8", errors="replace")
        lines = text.split("\n")
        self._pending = lines.pop()
        for line in lines:
            t = time_in_line(line)
            if t is not None:
                self.sim_time = t
            if self.divergence is None:
                self.divergence = divergence_in_line(line, self.courant_limit)


def log_tail(path: Path, n_lines: int = 30, start: int = 0) -> str:
    """The last ``n_lines`` lines of a log from byte ``start`` on ("" if absent)."""
    try:
        with open(path, "rb") as f:
            f.seek(0, 2)
            size = f.tell()
            begin = max(start, size - 64 * 1024)
            f.seek(begin)
            text = f.read().decode("utf-8", errors="replace")
    except FileNotFoundError:
        return ""
    # Blank lines carry nothing in an OpenFOAM log; keep n_lines that do.
    lines = [line for line in text.split("\n") if line.strip()]
    return "\n".join(lines[-n_lines:])
