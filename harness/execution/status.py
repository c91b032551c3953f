"""The state of each run of a campaign: manifest, scheduler and run folder together."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass
from pathlib import Path

from harness.execution.campaign_manifest import RunState, load_manifest
from harness.execution.logwatch import time_in_line
from harness.execution.run_state import (
    RunFolderError,
    find_run_folders,
    latest_written_time,
    load_run_spec,
    load_run_state,
    run_key,
    solver_log_path,
    task_is_alive,
)
from harness.execution.slurm import ACTIVE_STATES, SlurmError, scheduler_states

TAIL_BYTES = 64 * 1024


@dataclass(frozen=True)
class RunStatus:
    run: str
    state: str  # from the run folder's harness-run.json
    scheduler: str  # Slurm state of its array task, "-" when not submitted
    job_id: str | None
    written_time: float  # latest time folder (what a resume starts from)
    log_time: float | None  # last "Time = " in the solver log
    end_time: float
    wall_time_s: float
    attempts: int
    failure: str | None

    def as_dict(self) -> dict[str, object]:
        return asdict(self)


def last_logged_time(log: Path) -> float | None:
    try:
        with open(log, "rb") as f:
            f.seek(0, 2)
            f.seek(max(0, f.tell() - TAIL_BYTES))
            lines = f.read().decode("utf-8", errors="replace").splitlines()
    except FileNotFoundError:
        return None
    for line in reversed(lines):
        t = time_in_line(line)
        if t is not None:
            return t
    return None


def effective_state(
    state: RunState, task_alive: bool | None, scheduler: str, failure: str | None
) -> tuple[RunState, str | None]:
    """What a run's state really is when its recorded one can no longer be true: a
    'running' run whose task process is gone (killed with SIGKILL, node lost) and a
    'pending' run whose job left the queue without running it are failed (and
    resumable), so nobody waits for them forever."""
    scheduler_gone = scheduler != "-" and scheduler not in ACTIVE_STATES
    if state == RunState.running and (
        task_alive is False or (task_alive is None and scheduler_gone)
    ):
        return RunState.failed, "interrupted: its task process is gone (run or submit resumes it)"
    if state == RunState.pending and scheduler_gone:
        return RunState.failed, f"its job left the queue ({scheduler}) before it ran"
    return state, failure


def campaign_status(campaign: Path, env: Mapping[str, str] | None = None) -> list[RunStatus]:
    manifest = load_manifest(campaign)
    records = manifest.runs if manifest is not None else {}
    job_ids = [r.job_id for r in records.values() if r.job_id]
    try:
        states = scheduler_states(job_ids, env) if job_ids else {}
    except SlurmError:
        states = {}
    rows = []
    for run_dir in find_run_folders(campaign):
        key = run_key(campaign, run_dir)
        try:
            spec = load_run_spec(run_dir)
        except RunFolderError as err:
            rows.append(RunStatus(key, f"bad run.json: {err}", "-", None, 0.0, None, 0.0,
                                  0.0, 0, None))
            continue
        state = load_run_state(run_dir)
        record = records.get(key)
        job_id = record.job_id if record is not None else None
        scheduler = states.get(job_id, "gone") if job_id else "-"
        shown, failure = effective_state(state.state, task_is_alive(state), scheduler,
                                         state.failure)
        rows.append(RunStatus(
            run=key, state=shown.value, scheduler=scheduler, job_id=job_id,
            written_time=latest_written_time(run_dir),
            log_time=last_logged_time(solver_log_path(run_dir, spec)),
            end_time=spec.end_time, wall_time_s=round(state.wall_time_s, 1),
            attempts=state.attempts, failure=failure,
        ))
    return rows


def format_table(rows: list[RunStatus]) -> str:
    header = ("run", "state", "scheduler", "job", "time / end (s)", "written", "wall s",
              "tries", "failure")
    body = []
    for r in rows:
        now = r.log_time if r.log_time is not None else r.written_time
        failure = (r.failure or "")[:60]
        body.append((r.run, r.state, r.scheduler, r.job_id or "-",
                     f"{now:.4g} / {r.end_time:.4g}", f"{r.written_time:.4g}",
                     f"{r.wall_time_s:.1f}", str(r.attempts), failure))
    widths = [max(len(str(c)) for c in col) for col in zip(header, *body, strict=True)]
    lines = ["  ".join(str(c).ljust(w) for c, w in zip(row, widths, strict=True)).rstrip()
             for row in (header, *body)]
    return "\n".join(lines)
