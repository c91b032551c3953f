"""Reading a run folder: run.json (contracts/RUN_FOLDER.md) and the monitor CSVs."""

from __future__ import annotations

import csv
import io
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import NDArray

# run.json's model, shared with the writers: the one harness module postproc imports
# (it imports nothing from the harness itself, tests/test_layering.py)
from contracts.run_manifest import MonitorEntry as Monitor
from contracts.run_manifest import RunManifest, read_run_manifest

FloatArray = NDArray[np.float64]


def read_manifest(run_dir: Path) -> RunManifest:
    """The run folder's run.json through the one run-folder model (contracts/run_manifest.py)."""
    return read_run_manifest(run_dir)


# Rows listed one by one in a monitor's problems; further bad rows are counted.
MAX_LISTED_ROWS = 5
# pandas' default NA strings include "" and "NA": an empty cell is corruption here.
NAN_STRINGS = ["nan", "-nan", "NaN", "-NaN"]


@dataclass(frozen=True)
class MonitorProblem:
    """Something wrong in a monitor CSV, with the 1-based line it is on (None: the whole file).

    ``excluded`` is True when the monitor is left out of the statistics; False for a
    cut-off last line, which is dropped and the rest of the file used.
    """

    file: str
    line: int | None
    reason: str
    excluded: bool

    def message(self, monitor: str) -> str:
        where = f"{self.file} line {self.line}" if self.line is not None else self.file
        outcome = "monitor excluded from the statistics" if self.excluded else "line dropped"
        return f"{monitor}: {where}: {self.reason}: {outcome}"


@dataclass(frozen=True)
class MonitorTable:
    """A monitor CSV as read: the samples (None when the file is excluded) and what was wrong."""

    frame: pd.DataFrame | None
    problems: list[MonitorProblem]


def _bad_field(fields: list[str], columns: list[str]) -> str | None:
    """Why a row's fields are not all numbers, or None when they are."""
    for column, cell in zip(columns, fields):
        try:
            float(cell)
        except ValueError:
            return f"{cell.strip()!r} in column {column} is not a number"
    return None


def _fields(n: int) -> str:
    return f"{n} field" if n == 1 else f"{n} fields"


def _listed(problems: list[MonitorProblem], file: str, what: str) -> list[MonitorProblem]:
    if len(problems) <= MAX_LISTED_ROWS:
        return problems
    extra = len(problems) - MAX_LISTED_ROWS
    return problems[:MAX_LISTED_ROWS] + [MonitorProblem(file, None, f"{extra} more rows {what}", True)]


def _parse_rows(body: bytes, columns: list[str], n_rows: int, n_commas: int) -> pd.DataFrame | None:
    """The rows as numbers when every row has every field and every field is a number
    (the normal path, checked without a Python loop over the rows); None otherwise.

    Every row has the header's width exactly when the commas add up to that, no row
    is longer (pandas raises on a long row; a long first row, which it would read as
    an index, warns with index_col=False) and pandas finds as many rows as there are
    line ends (a blank line, a stray carriage return).
    """
    if n_commas != n_rows * (len(columns) - 1):
        return None
    with warnings.catch_warnings():
        warnings.simplefilter("error", pd.errors.ParserWarning)
        try:
            # QUOTE_NONE: a stray quote must not join lines; no dtype given, as pandas parses
            # faster by inference: a column that is not all numbers comes back as object.
            frame = pd.read_csv(io.BytesIO(body), header=None, names=columns, index_col=False,
                                keep_default_na=False, na_values=NAN_STRINGS, skipinitialspace=True,
                                quoting=csv.QUOTE_NONE)
        except (pd.errors.ParserError, pd.errors.ParserWarning):
            return None
    if len(frame) != n_rows or any(d.kind not in "iuf" for d in frame.dtypes):
        return None
    return frame


def _locate(body: bytes, columns: list[str], label: str) -> list[MonitorProblem]:
    """The rows of a monitor that _parse_rows refused, with their lines and reasons."""
    n_fields = len(columns)
    lines = [line.removesuffix("\r") for line in body.decode("utf-8", errors="replace").split("\n")[:-1]]
    wrong_width = [MonitorProblem(label, i + 2, f"{_fields(line.count(',') + 1)}, the header has {n_fields}", True)
                   for i, line in enumerate(lines) if line.count(",") != n_fields - 1]
    if wrong_width:
        return _listed(wrong_width, label, "with the wrong number of fields")
    not_numbers = [MonitorProblem(label, i + 2, why, True) for i, line in enumerate(lines)
                   if (why := _bad_field(line.split(","), columns)) is not None]
    if not_numbers:
        return _listed(not_numbers, label, "with a value that is not a number")
    return [MonitorProblem(label, None, "not readable as rows of numbers (a stray carriage return?)", True)]


def read_monitor(path: Path, file: str | None = None) -> MonitorTable:
    """A monitor CSV (contracts/RUN_FOLDER.md) read strictly: one row per sample, time first.

    Every row must have the header's number of fields, every field must be a number
    ('nan' for a missing value) and the sample times must increase. A last line
    without its line end is a write cut off by a kill (the solver ends every row with
    one): it is dropped with a note, as the harness's resume does. Any other defect
    excludes the monitor (``frame`` None), each problem naming its line and reason.
    ``file`` is the name used in the problems (default: the path).
    """
    label = file if file is not None else str(path)
    raw = Path(path).read_bytes()
    header_end = raw.find(b"\n")
    header = (raw if header_end < 0 else raw[:header_end]).decode("utf-8", errors="replace").rstrip("\r")
    if not header.strip():
        return MonitorTable(None, [MonitorProblem(label, 1 if raw else None, "no header line", True)])
    columns = [c.strip() for c in header.split(",")]
    if columns[0] != "time":
        return MonitorTable(None, [MonitorProblem(
            label, 1, f"first column must be 'time', header is {columns}", True)])
    n_fields = len(columns)
    empty = pd.DataFrame({c: np.empty(0) for c in columns})
    if header_end < 0:
        return MonitorTable(empty, [])
    problems: list[MonitorProblem] = []
    body = raw[header_end + 1:]
    if body and not body.endswith(b"\n"):
        cut = body.rfind(b"\n") + 1
        fields = body[cut:].decode("utf-8", errors="replace").split(",")
        if len(fields) < n_fields:
            why = f"{len(fields)} of {n_fields} fields"
        elif len(fields) > n_fields:
            why = f"{_fields(len(fields))}, the header has {n_fields}"
        else:
            why = _bad_field(fields, columns) or "complete fields, but its last number may be cut short"
        line = body.count(b"\n", 0, cut) + 2
        problems.append(MonitorProblem(label, line, f"last line cut off mid-write ({why}, no line end)", False))
        body = body[:cut]
    # Rows and commas counted by numpy (faster than bytes.count): the normal path must
    # stay as fast as a plain read_csv.
    chars = np.frombuffer(body, dtype=np.uint8)
    n_rows = int(np.count_nonzero(chars == ord("\n")))
    if not n_rows:
        return MonitorTable(empty, problems)
    frame = _parse_rows(body, columns, n_rows, int(np.count_nonzero(chars == ord(","))))
    if frame is None:
        return MonitorTable(None, problems + _locate(body, columns, label))
    frame = frame.astype(float)
    t = frame["time"].to_numpy()
    bad_time = [MonitorProblem(label, int(i) + 2, "sample time is not a number", True) for i in np.flatnonzero(np.isnan(t))]
    bad_time += [MonitorProblem(label, int(i) + 3, f"sample time {t[i + 1]:.10g} does not follow {t[i]:.10g}", True)
                 for i in np.flatnonzero(~(np.diff(t) > 0)) if not (np.isnan(t[i]) or np.isnan(t[i + 1]))]
    if bad_time:
        bad_time.sort(key=lambda p: p.line or 0)
        return MonitorTable(None, problems + _listed(bad_time, label, "with a sample time out of order"))
    return MonitorTable(frame, problems)


def box_x_centres(monitor: Monitor) -> list[float] | None:
    """Profile abscissa: x_centres from run.json, else the x mid-points of the boxes."""
    if monitor.x_centres is not None:
        return list(monitor.x_centres)
    if monitor.boxes:
        return [0.5 * (box[0][0] + box[1][0]) for box in monitor.boxes]
    return None


def indexed_columns(frame: pd.DataFrame, prefix: str) -> list[str]:
    """Columns prefix_0, prefix_1, ... in index order (box index or particle type)."""
    cols = [c for c in frame.columns if c.startswith(prefix + "_") and c[len(prefix) + 1 :].isdigit()]
    return sorted(cols, key=lambda c: int(c[len(prefix) + 1 :]))


def velocity_with_empty_as_nan(frame: pd.DataFrame, component: str = "uy") -> tuple[list[str], FloatArray]:
    """Box velocities (n_samples, n_boxes) with samples of boxes holding no particle set to nan.

    A box with n_k = 0 has no velocity: it is missing (contracts/RESULTS.md, `n_excluded_empty`), whatever
    number the solver wrote there.
    """
    cols = indexed_columns(frame, component)
    values = frame[cols].to_numpy(dtype=float, copy=True)
    for j, col in enumerate(cols):
        count_col = "n_" + col.split("_", 1)[1]
        if count_col in frame:
            values[frame[count_col].to_numpy(dtype=float) <= 0, j] = np.nan
    return cols, values
