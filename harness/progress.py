"""Progress output that suits where it goes: a tqdm bar on a terminal, plain
periodic lines otherwise.

A bar redraws itself with carriage returns and cursor-movement escapes; in a file
(CI logs, Slurm ``.out`` files, ``make report > log``) those become unreadable
noise. When the stream is not a TTY, a progress indicator writes one ordinary
line at most every
``HARNESS_PROGRESS_INTERVAL_S`` seconds (default 10), once at the start and once at
the end, and nothing else:
``<desc>: <percent>% <n>/<total> <unit> (<elapsed> s elapsed)``.
"""

from __future__ import annotations

import os
import sys
import time
from collections.abc import Iterable, Iterator
from typing import Any, TextIO, TypeVar

from tqdm import tqdm

DEFAULT_INTERVAL_S = 10.0
INTERVAL_ENV = "HARNESS_PROGRESS_INTERVAL_S"

T = TypeVar("T")


def is_terminal(stream: TextIO) -> bool:
    try:
        return stream.isatty()
    except (AttributeError, ValueError):  # closed or not a real stream
        return False


def plain_interval_s() -> float:
    try:
        return max(0.0, float(os.environ.get(INTERVAL_ENV, DEFAULT_INTERVAL_S)))
    except ValueError:
        return DEFAULT_INTERVAL_S


def _number(x: float) -> str:
    return f"{x:.4g}"


class Progress:
    """Progress of ``n`` towards ``total`` (simulated seconds, runs, ...)."""

    def __init__(
        self,
        total: float | None,
        desc: str,
        unit: str = "",
        initial: float = 0.0,
        file: TextIO | None = None,
        leave: bool = True,
        position: int | None = None,
        bar_format: str | None = None,
        start_line: bool = True,
    ) -> None:
        self.file = file if file is not None else sys.stderr
        self.total = total
        self.desc = desc
        self.unit = unit
        self.n = float(initial)
        self._bar: Any = None
        self._closed = False
        if is_terminal(self.file):
            self._bar = tqdm(total=total, initial=initial, desc=desc, unit=unit or "it", leave=leave,
                             position=position, bar_format=bar_format, file=self.file, mininterval=1.0)
        else:
            self._started = time.monotonic()
            self._last_line = self._started
            self._interval = plain_interval_s()
            if start_line:
                self._line()

    @property
    def is_bar(self) -> bool:
        return self._bar is not None

    def _line(self) -> None:
        elapsed = time.monotonic() - self._started
        done = _number(self.n) if self.total is None else f"{_number(self.n)}/{_number(self.total)}"
        pct = f"{100 * self.n / self.total:.0f}% " if self.total else ""
        unit = f" {self.unit}" if self.unit else ""
        self.file.write(f"{self.desc}: {pct}{done}{unit} ({elapsed:.0f} s elapsed)\n")
        self.file.flush()
        self._last_line = time.monotonic()

    def update(self, advance: float) -> None:
        """Move forward by ``advance`` (tqdm's rate and ETA follow updates)."""
        if advance <= 0:
            return
        self.n += advance
        if self._bar is not None:
            self._bar.update(advance)
        elif time.monotonic() - self._last_line >= self._interval:
            self._line()

    def advance_to(self, value: float) -> None:
        """Set the progress to ``value`` (capped at the total), never backwards."""
        if self.total is not None:
            value = min(value, self.total)
        self.update(value - self.n)

    def close(self, final_line: bool = True) -> None:
        """End the bar; in plain mode write the last line (unless ``final_line`` is
        False: an operation that failed says so itself, in one line)."""
        if self._closed:
            return
        self._closed = True
        if self._bar is not None:
            self._bar.close()
        elif final_line:
            self._line()


def write(text: str, file: TextIO | None = None) -> None:
    """A message between progress output (above the bars on a terminal)."""
    file = file if file is not None else sys.stderr
    if is_terminal(file):
        tqdm.write(text, file=file)
    else:
        file.write(text + "\n")
        file.flush()


def iterate(items: Iterable[T], desc: str, unit: str = "", file: TextIO | None = None) -> Iterator[T]:
    """Iterate over ``items`` with progress of the count (plain mode: periodic
    lines and a last one, none when the loop ends by an exception)."""
    items = list(items)
    progress = Progress(len(items), desc, unit, file=file, start_line=False)
    completed = False
    try:
        for item in items:
            yield item
            progress.update(1)
        completed = True
    finally:
        progress.close(final_line=completed)
