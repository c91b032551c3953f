"""The whole cost of a run: every segment of a resumed run, added up (issue 22).

A run that was interrupted and resumed ran in *segments*, one per solve command the
task started (each begins with a ``// harness: <command> (attempt N, <iso time>, host
H)`` line in ``log.<solver>``, which is appended on resume). The solver writes
``timing.json`` only when it ends, for its own segment; a killed segment leaves none,
and a segment killed with its task (SIGKILL, the OOM killer, a machine shutdown)
leaves nothing but its log. So each segment's figures come from the best source left:

- ``wall_s``: the solver's ``wall_time_s`` of that segment (exact; timing.json), else
  the task's own clock (exact; the task survived: SIGTERM, a solver crash), else the
  last ``ClockTime = Y s`` line of the segment's log (whole seconds; source ``log``);
- ``cpu_s``: the CPU seconds of the task's children, i.e. mpirun and every rank
  (exact; ``getrusage``), else the last ``ExecutionTime = X s`` of the log, which is
  rank 0's CPU time, times the ranks (an estimate; source ``log``);
- ``gas_steps``: the ``Time = t`` lines of the segment (every gas step; exact as far
  as the log was written); ``gas_steps_kept``: those at or before the time the next
  segment restarted from (the rest were redone), all of them for the last segment of
  a finished run;
- ``solver``: the segment's own timing.json (the DEM / gas / coupling / I/O split), only
  for segments that ended normally.

``cpu_time.json`` is the ledger the task keeps: ``cpu_s`` and ``wall_s`` (totals),
``segments`` (the list above). ``timing.json`` is rewritten from it after each segment:
the last segment's keys (``per_rank``, ``peak_rss_mb``, ...) with the totals in
``wall_time_s`` (every segment), ``dem_s``/``gas_s``/``coupling_s``/``io_s`` (the
segments with a split; ``split_wall_s`` is their wall), ``n_gas_steps`` (run) and
``n_gas_steps_kept``, ``start_time`` of the first segment, ``segments`` and
``last_segment`` (the solver's own file). Accounting runs at the start of each attempt
too, so a segment killed by a shutdown counts as soon as the folder is touched again.

A ``cpu_time.json`` written before segments existed is ``{"cpu_s": X}``: the CPU seconds
of every attempt whose task ended, added up, nothing per attempt. It becomes one
segment (``"attempts": [1, L]``, the attempts before the task that found it) with that
``cpu_s`` (source ``cpu_time.json before segments``), the wall time harness-run.json had
added up for those attempts (source ``harness-run.json before segments``) and the gas
steps of their log segments; their log segments are not counted again.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from harness.execution.campaign_manifest import atomic_write_json

CPU_TIME_FILE = "cpu_time.json"
TIMING_FILE = "timing.json"
SPLIT_KEYS = ("dem_s", "gas_s", "coupling_s", "io_s")

HEADER = re.compile(r"^// harness: (?!resume:|lock:|segment )(?P<command>.+) \(attempt (?P<attempt>\d+), "
                    r"(?P<started>[^,]+), host (?P<host>[^)]*)\)\s*$")
SEGMENT_START = re.compile(r"^// harness: segment starts at t = (?P<t>\S+)\s*$")
TIME_LINE = re.compile(r"^Time = (?P<t>[-+0-9.eE]+)\s*$")
EXEC_LINE = re.compile(r"^ExecutionTime = (?P<cpu>[-+0-9.eE]+) s\s+ClockTime = (?P<clock>[-+0-9.eE]+) s")


@dataclass
class LogSegment:
    attempt: int
    started: str
    host: str
    restart_time: float | None = None
    times: list[float] = field(default_factory=list)
    cpu_s: float | None = None  # rank 0, last ExecutionTime line
    clock_s: float | None = None  # last ClockTime line
    ended: bool = False  # the solver printed "End"


def parse_log(log: Path) -> list[LogSegment]:
    """The segments of a solver log, in order."""
    segments: list[LogSegment] = []
    pending_start: float | None = None
    try:
        text = log.read_text(errors="replace")
    except OSError:
        return []
    for line in text.splitlines():
        m = SEGMENT_START.match(line)
        if m:
            try:
                pending_start = float(m["t"])
            except ValueError:
                pending_start = None
            continue
        m = HEADER.match(line)
        if m:
            segments.append(LogSegment(int(m["attempt"]), m["started"], m["host"], pending_start))
            pending_start = None
            continue
        if not segments:
            continue
        seg = segments[-1]
        m = TIME_LINE.match(line)
        if m:
            try:
                seg.times.append(float(m["t"]))
            except ValueError:
                pass
            continue
        m = EXEC_LINE.match(line)
        if m:
            seg.cpu_s, seg.clock_s = float(m["cpu"]), float(m["clock"])
            continue
        if line.strip() == "End":
            seg.ended = True
    return segments


def _read(path: Path) -> dict[str, Any]:
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def fresh_solver_timing(run_dir: Path, since_epoch: float) -> dict[str, Any] | None:
    """timing.json as the solver wrote it in this segment (not one rewritten here)."""
    path = Path(run_dir) / TIMING_FILE
    try:
        if path.stat().st_mtime < since_epoch:
            return None
    except OSError:
        return None
    data = _read(path)
    return data if data and "segments" not in data else None


@dataclass(frozen=True)
class Prior:
    """What harness-run.json says of the attempts before the current task's: read only
    to carry a ledger written before segments existed (which has no per-attempt figures)."""

    attempts: int  # attempts that ran before this one
    wall_s: float  # their wall time, as harness-run.json added it up


LEGACY_CPU_SOURCE = "cpu_time.json before segments"
LEGACY_WALL_SOURCE = "harness-run.json before segments"


def legacy_segment(ledger: dict[str, Any], prior: Prior | None) -> dict[str, Any] | None:
    """The one segment an old-format ledger (``{"cpu_s": X}``, no ``segments``) stands
    for, or None when the ledger is not of that form."""
    if "segments" in ledger or not isinstance(ledger.get("cpu_s"), (int, float)):
        return None
    last = prior.attempts if prior is not None else 0
    entry: dict[str, Any] = {"attempt": last, "attempts": [1, last],
                             "cpu_s": float(ledger["cpu_s"]), "cpu_source": LEGACY_CPU_SOURCE}
    if prior is not None:
        entry["wall_s"], entry["wall_source"] = float(prior.wall_s), LEGACY_WALL_SOURCE
    return entry


def account(run_dir: Path, np_: int, *, finished: bool, latest_time: float | None,
            exact: dict[int, dict[str, Any]] | None = None, log: Path | None = None,
            prior: Prior | None = None) -> dict[str, Any]:
    """Rebuild cpu_time.json and timing.json from the log and what the task measured.

    ``exact``: per attempt, what this task measured ({"wall_s", "cpu_s", "solver"}).
    ``latest_time``: the time a resume would start from now (the kept steps of the
    last segment of an unfinished run). ``prior``: the attempts before this task's, for
    a ledger of the format before segments. Returns the new cpu_time.json."""
    run_dir = Path(run_dir)
    ledger = _read(run_dir / CPU_TIME_FILE)
    old = legacy_segment(ledger, prior)
    known = {int(s["attempt"]): s for s in ([old] if old else ledger.get("segments", []))
             if isinstance(s, dict) and "attempt" in s}
    # attempts that a carried-over old ledger stands for: not segments of their own
    covered = {a: attempt for attempt, s in known.items() if isinstance(s.get("attempts"), list)
               for a in range(int(s["attempts"][0]), int(s["attempts"][1]) + 1)}
    for attempt, figures in (exact or {}).items():
        known[attempt] = {**known.get(attempt, {}), **figures, "attempt": attempt}
    segments_in_log: list[LogSegment] = []
    if log is not None:  # log.<solver> (run_state.solver_log_path)
        segments_in_log = parse_log(log)
    else:  # the first log with harness headers and gas steps
        for candidate in sorted(run_dir.glob("log.*")):
            if candidate.name == "log.harness" or not any(HEADER.match(line) for line in _head_lines(candidate)):
                continue
            found = parse_log(candidate)
            if any(s.times for s in found):
                segments_in_log = found
                break
    # a log segment per attempt (an attempt with several solve commands: the last one)
    by_attempt: dict[int, LogSegment] = {}
    for seg in segments_in_log:
        by_attempt[seg.attempt] = seg
    in_log = sorted(by_attempt)
    steps: dict[int, dict[str, Any]] = {}  # per log segment: its times and the steps kept
    for i, attempt in enumerate(in_log):
        seg = by_attempt[attempt]
        boundary = _restart_of(by_attempt[in_log[i + 1]]) if i + 1 < len(in_log) else (
            math.inf if finished else latest_time)
        steps[attempt] = {
            "started": seg.started, "host": seg.host,
            "t_start": seg.restart_time if seg.restart_time is not None else (min(seg.times) if seg.times else None),
            "t_end": max(seg.times) if seg.times else None,
            "gas_steps": len(seg.times),
            "gas_steps_kept": len(seg.times) if boundary is None else sum(
                t <= boundary * (1 + 1e-9) + 1e-12 for t in seg.times)}
    attempts = sorted((set(by_attempt) - set(covered)) | set(known))
    out = []
    for attempt in attempts:
        entry: dict[str, Any] = {"attempt": attempt}
        had = known.get(attempt, {})
        if isinstance(had.get("attempts"), list):
            entry["attempts"] = had["attempts"]
        mine = [steps[a] for a, owner in covered.items() if owner == attempt and a in steps] \
            if attempt in covered.values() else ([steps[attempt]] if attempt in steps else [])
        if mine:
            entry.update(started=mine[0]["started"], host=mine[-1]["host"], t_start=mine[0]["t_start"])
            ends = [m["t_end"] for m in mine if m["t_end"] is not None]
            entry["t_end"] = max(ends) if ends else None
            entry["gas_steps"] = sum(m["gas_steps"] for m in mine)
            entry["gas_steps_kept"] = sum(m["gas_steps_kept"] for m in mine)
        # the log's clock and CPU lines stand for one attempt, not for a carried-over ledger
        seg = None if "attempts" in entry else by_attempt.get(attempt)
        solver = had.get("solver")
        if isinstance(solver, dict):
            entry["solver"] = solver
        # wall: solver's own > task's clock > log
        if had.get("wall_source") == LEGACY_WALL_SOURCE and isinstance(had.get("wall_s"), (int, float)):
            entry["wall_s"], entry["wall_source"] = float(had["wall_s"]), LEGACY_WALL_SOURCE
        elif isinstance(solver, dict) and isinstance(solver.get("wall_time_s"), (int, float)):
            entry["wall_s"], entry["wall_source"] = float(solver["wall_time_s"]), "timing.json"
        elif isinstance(had.get("wall_s"), (int, float)) and had.get("wall_source", "harness") == "harness":
            entry["wall_s"], entry["wall_source"] = float(had["wall_s"]), "harness"
        elif seg is not None and seg.clock_s is not None:
            entry["wall_s"], entry["wall_source"] = seg.clock_s, "log"
        else:
            entry["wall_s"], entry["wall_source"] = 0.0, "none"
        if isinstance(had.get("cpu_s"), (int, float)) and had.get("cpu_source") == LEGACY_CPU_SOURCE:
            entry["cpu_s"], entry["cpu_source"] = float(had["cpu_s"]), LEGACY_CPU_SOURCE
        elif isinstance(had.get("cpu_s"), (int, float)) and had.get("cpu_source", "harness") == "harness":
            entry["cpu_s"], entry["cpu_source"] = float(had["cpu_s"]), "harness"
        elif seg is not None and seg.cpu_s is not None:
            entry["cpu_s"], entry["cpu_source"] = round(seg.cpu_s * np_, 3), "log (rank 0 x ranks)"
        else:
            entry["cpu_s"], entry["cpu_source"] = 0.0, "none"
        out.append(entry)
    ledger = {"cpu_s": round(sum(e["cpu_s"] for e in out), 3),
              "wall_s": round(sum(e["wall_s"] for e in out), 3),
              "segments": out}
    atomic_write_json(run_dir / CPU_TIME_FILE, ledger)
    _write_timing(run_dir, out)
    return ledger


def _head_lines(path: Path, n: int = 400) -> list[str]:
    try:
        with open(path, errors="replace") as f:
            return [next(f) for _ in range(n)]
    except StopIteration:
        with open(path, errors="replace") as f:
            return f.read().splitlines()
    except OSError:
        return []


def _restart_of(seg: LogSegment) -> float | None:
    if seg.restart_time is not None:
        return seg.restart_time
    if seg.times:  # an older log: before its first step (steps are far more than 1e-6 t apart)
        first = min(seg.times)
        return first - 1e-6 * abs(first) - 1e-11
    return None


def _write_timing(run_dir: Path, segments: list[dict[str, Any]]) -> None:
    split = [s for s in segments if isinstance(s.get("solver"), dict)]
    if not split:
        return  # no segment ended normally: the solver never wrote one; none is made up
    last = split[-1]["solver"]
    timing: dict[str, Any] = dict(last)
    timing["wall_time_s"] = round(sum(s["wall_s"] for s in segments), 3)
    for key in SPLIT_KEYS:
        values = [s["solver"].get(key) for s in split if isinstance(s["solver"].get(key), (int, float))]
        if values:
            timing[key] = round(sum(values), 6)
    timing["split_wall_s"] = round(sum(s["wall_s"] for s in split), 3)
    steps = [s.get("gas_steps") for s in segments if isinstance(s.get("gas_steps"), int)]
    if steps:
        timing["n_gas_steps"] = sum(steps)
        timing["n_gas_steps_kept"] = sum(s.get("gas_steps_kept") or 0 for s in segments)
    split_steps = [s["solver"].get("n_gas_steps") for s in split if isinstance(s["solver"].get("n_gas_steps"), int)]
    if split_steps:  # the gas steps of the segments whose split is in dem_s, gas_s, ...
        timing["split_n_gas_steps"] = sum(split_steps)
    dem = [s["solver"].get("n_dem_steps") for s in split if isinstance(s["solver"].get("n_dem_steps"), int)]
    if dem:
        timing["n_dem_steps"] = sum(dem)
    starts = [s.get("t_start") for s in segments if isinstance(s.get("t_start"), (int, float))]
    first = split[0]["solver"].get("start_time")
    timing["start_time"] = min([*starts, *([first] if isinstance(first, (int, float)) else [])], default=0.0)
    timing["segments"] = [{k: v for k, v in s.items() if k != "solver"} | (
        {"split": {k: s["solver"].get(k) for k in ("wall_time_s", *SPLIT_KEYS, "n_gas_steps", "n_dem_steps")}}
        if isinstance(s.get("solver"), dict) else {}) for s in segments]
    timing["last_segment"] = last
    atomic_write_json(run_dir / TIMING_FILE, timing)


def segment_start_line(restart_time: float) -> str:
    return f"// harness: segment starts at t = {restart_time!r}\n"

