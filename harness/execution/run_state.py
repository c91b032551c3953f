"""What the execution side reads from a run folder (contracts/RUN_FOLDER.md) and the
per-run state file it keeps there.

``run.json`` is written by the run-folder builder and read here through its one model
(contracts/run_manifest.py), with the keys that running needs required.
``harness-run.json`` is owned by execution: whether the prepare steps ran, the
state of the last attempt, and accumulated wall time. It lives in the run folder so
that a run carries its own state wherever it is executed (local or Slurm node).
"""

from __future__ import annotations

import math
import os
import socket
from dataclasses import dataclass
from pathlib import Path

from pydantic import Field

from contracts.run_manifest import RUN_JSON, Commands, RunManifest
from harness.execution.campaign_manifest import ATTEMPT_FIELDS, LastAttempt, RunState, atomic_write_json, read_state_model

STATE_FILE = "harness-run.json"


class RunFolderError(ValueError):
    """A run folder is missing or its run.json is not what the contract says."""


class RunSpec(RunManifest):
    """run.json of a folder that is to be run: the one manifest model
    (contracts/run_manifest.py) with the keys that running needs required."""

    end_time: float = Field(gt=0)
    commands: Commands


class RunStateFile(LastAttempt):
    """Contents of ``harness-run.json``: whether the prepare steps ran, the task
    process of the last attempt and how that attempt went (the fields shared with
    the campaign manifest's run record)."""

    schema_: int = Field(1, alias="schema")
    prepared: bool = False
    prepared_at: str | None = None
    pid: int | None = None  # the task process of the last attempt, to tell a live run from a killed one

    # pid after host, as harness-run.json has always had it
    key_order = ("schema_", "prepared", "prepared_at", *ATTEMPT_FIELDS[:3], "pid", *ATTEMPT_FIELDS[3:])


def task_is_alive(state: RunStateFile) -> bool | None:
    """Whether a run recorded as running still has its task process: True/False on
    the host it ran on, None elsewhere (ask the scheduler there)."""
    if state.state != RunState.running or state.pid is None:
        return False
    if state.host != socket.gethostname():
        return None
    try:
        cmdline = Path(f"/proc/{state.pid}/cmdline").read_bytes()
    except OSError:
        return False
    return b"harness.execution.task" in cmdline


def load_run_spec(run_dir: Path) -> RunSpec:
    path = Path(run_dir) / RUN_JSON
    try:
        return read_state_model(path, RunSpec, RunFolderError)
    except FileNotFoundError:
        raise RunFolderError(f"{path}: no run.json (is this a run folder?)") from None


def load_run_state(run_dir: Path) -> RunStateFile:
    path = Path(run_dir) / STATE_FILE
    if not path.is_file():
        return RunStateFile(schema=1)
    return read_state_model(path, RunStateFile, RunFolderError)


def save_run_state(run_dir: Path, state: RunStateFile) -> None:
    atomic_write_json(Path(run_dir) / STATE_FILE, state.model_dump(mode="json", by_alias=True))


def solver_log_path(run_dir: Path, spec: RunSpec) -> Path:
    """Where the solve command's output goes (``log.<solver>``, contracts/RUN_FOLDER.md)."""
    return Path(run_dir) / f"log.{spec.solver_name}"


def _time_value(name: str) -> float | None:
    try:
        value = float(name)
    except ValueError:
        return None
    return value if math.isfinite(value) else None


# The coupled solver writes a time in this order (contracts/RUN_FOLDER.md, Restart):
# the DEM restart (to <name>.restart.tmp, then renamed), the gas time folder on each
# rank, then the marker WRITE_COMPLETE in each gas time folder.
RESTART_DIR = Path("dem") / "restart"
RESTART_SUFFIX = ".restart"
PARTIAL_SUFFIX = ".tmp"
WRITE_COMPLETE = Path("uniform") / "writeComplete"


@dataclass(frozen=True)
class WrittenTime:
    """One time name found in a run folder, and which of its parts are on disk."""

    name: str
    value: float
    restart: bool  # dem/restart/<name>.restart
    gas_folders: int  # gas roots holding a <name>/ folder
    gas_complete: int  # gas roots whose <name>/ has the completion marker
    n_roots: int

    @property
    def resumable(self) -> bool:
        return self.restart and self.gas_complete == self.n_roots


def gas_roots(run_dir: Path) -> list[Path]:
    """Where the gas time folders are: processor0..N-1 of a decomposed case (every
    rank writes its own), else the case folder."""
    run_dir = Path(run_dir)
    processors = sorted(
        (int(p.name[len("processor"):]), p) for p in run_dir.glob("processor*")
        if p.is_dir() and p.name[len("processor"):].isdigit()
    )
    return [p for _, p in processors] if processors else [run_dir]


def _numeric_dirs(folder: Path) -> dict[str, float]:
    if not folder.is_dir():
        return {}
    found = {}
    with os.scandir(folder) as entries:
        for entry in entries:
            value = _time_value(entry.name)
            if entry.is_dir() and value is not None and value > 0:
                found[entry.name] = value
    return found


def written_times(run_dir: Path) -> list[WrittenTime]:
    """Every time > 0 that has any part written (a gas folder on some rank or a
    finished restart file), in increasing time order."""
    run_dir = Path(run_dir)
    roots = gas_roots(run_dir)
    per_root = [_numeric_dirs(root) for root in roots]
    names: dict[str, float] = {}
    for found in per_root:
        names.update(found)
    restart_dir = run_dir / RESTART_DIR
    restarts: set[str] = set()
    if restart_dir.is_dir():
        for path in restart_dir.iterdir():
            if path.name.endswith(RESTART_SUFFIX) and path.is_file():
                name = path.name[: -len(RESTART_SUFFIX)]
                value = _time_value(name)
                if value is not None and value > 0:
                    restarts.add(name)
                    names[name] = value
    times = []
    for name, value in names.items():
        restart_mtime = (restart_dir / f"{name}{RESTART_SUFFIX}").stat().st_mtime_ns \
            if name in restarts else None
        times.append(WrittenTime(
            name=name, value=value, restart=name in restarts,
            gas_folders=sum(name in found for found in per_root),
            gas_complete=sum(_gas_complete(root / name, restart_mtime) for root in roots),
            n_roots=len(roots),
        ))
    return sorted(times, key=lambda t: t.value)


def _gas_complete(folder: Path, restart_mtime: int | None) -> bool:
    """The completion marker is there; or, for a time written by a solver older than
    the marker (gas folder first, DEM restart last), every file of the folder is
    strictly older than the restart file: that order finished both. (The current
    order writes the gas files after the restart, so without their marker they never
    pass this; strictly older, as file times are only as fine as the kernel's tick.)"""
    if (folder / WRITE_COMPLETE).is_file():
        return True
    if restart_mtime is None or not folder.is_dir():
        return False
    files = [p for p in folder.rglob("*") if p.is_file()]
    return bool(files) and all(p.stat().st_mtime_ns < restart_mtime for p in files)


def latest_written_time(run_dir: Path) -> float:
    """The time the solver resumes from: the latest time with both its DEM restart
    and a complete gas time folder on every rank; 0.0 when there is none (a fresh
    start). Later, incomplete times are removed before a relaunch
    (``harness.execution.resume.discard_incomplete_writes``)."""
    resumable = [t.value for t in written_times(run_dir) if t.resumable]
    return max(resumable, default=0.0)


def find_run_folders(campaign: Path) -> list[Path]:
    """Every ``<campaign>/<case>/<run_id>/`` holding a run.json, sorted."""
    return sorted(p.parent for p in Path(campaign).glob(f"*/*/{RUN_JSON}"))


def run_key(campaign: Path, run_dir: Path) -> str:
    """A run's key in the campaign manifest: its folder relative to the campaign."""
    return Path(run_dir).resolve().relative_to(Path(campaign).resolve()).as_posix()
