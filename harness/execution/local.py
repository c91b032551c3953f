"""Run the unfinished runs of a campaign on this machine, several at a time.

Each run is executed by its own ``python -m harness.execution.task`` process (the
same code path as a Slurm array task), so a crash of one run cannot take the others
down. Runs start, largest estimated cost first, while the sum of their MPI ranks
fits the cores; a run wider than the machine runs alone. Progress: one bar per
active run (simulated time / end time, read from the ``Time = <t>`` lines of its
solver log as it grows, with tqdm's ETA) and one for the campaign.

The task processes stay in the runner's process group: Ctrl-C or SIGTERM of the
group reaches them and each stops its solver job (mpirun and every rank). Each task
starts its solver in a session of its own, so a SIGKILL of the group reaches the
tasks only: mpirun then gets SIGTERM from the kernel (its parent died) and stops its
ranks, and the next ``harness run`` stops whatever is left before it resumes the
folder (harness/execution/job_lock.py).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TextIO

from harness import progress as progress_output
from harness.execution import disk, job_lock
from harness.execution.campaign_manifest import Manifest, RunRecord, RunState, new_manifest, now_iso, update_manifest
from harness.execution.logwatch import LogWatcher, log_tail
from harness.execution.run_state import (
    RunSpec,
    latest_written_time,
    load_run_spec,
    load_run_state,
    run_key,
    save_run_state,
    solver_log_path,
    task_is_alive,
)
from harness.toolchain_env import REPO_ROOT

POLL_S = 0.5
TASK_LOG = "log.harness"


class TierMismatch(ValueError):
    pass


@dataclass
class _Active:
    run_dir: Path
    key: str
    spec: RunSpec
    proc: subprocess.Popen[bytes]
    watcher: LogWatcher
    bar: progress_output.Progress | None
    started: float = field(default_factory=time.monotonic)


def prepare_manifest(
    campaign: Path, tier: str, run_dirs: list[Path], keep: frozenset[str] = frozenset()
) -> Manifest:
    """Create or refresh campaign.json: one record per run, its state taken from the
    run folder (a run left 'running' by a killed harness becomes 'pending'); the
    records of the runs in ``keep`` (queued in a scheduler) are left as they are."""

    def change(manifest: Manifest | None) -> Manifest:
        if manifest is None:
            manifest = new_manifest(tier, REPO_ROOT)
        elif manifest.tier != tier:
            raise TierMismatch(
                f"{campaign}/campaign.json: campaign is tier {manifest.tier!r}, not {tier!r}"
            )
        manifest.ended = None
        for run_dir in run_dirs:
            spec = load_run_spec(run_dir)
            state = load_run_state(run_dir)
            key = run_key(campaign, run_dir)
            if key in keep and key in manifest.runs:
                continue
            record = manifest.runs.get(key) or RunRecord(case=spec.case, run_id=spec.run_id)
            record.np = spec.np
            stale = state.state == RunState.running and task_is_alive(state) is False
            record.state = RunState.pending if stale else state.state
            manifest.runs[key] = record
        return manifest

    return update_manifest(campaign, change)


def _is_finished(run_dir: Path) -> bool:
    return load_run_state(run_dir).state == RunState.finished


def _bar_format() -> str:
    return "{desc}: {percentage:3.0f}%|{bar}| t={n:.4g}/{total:.4g} s [{elapsed}<{remaining}]"


class LocalRunner:
    def __init__(
        self,
        campaign: Path,
        run_dirs: list[Path],
        cores: int | None = None,
        progress: bool = True,
        out: TextIO | None = None,
    ) -> None:
        self.campaign = Path(campaign).resolve()
        self.run_dirs = [Path(r).resolve() for r in run_dirs]
        self.cores = cores or os.cpu_count() or 1
        self.progress = progress
        self.out = out if out is not None else sys.stderr
        self.failed: list[str] = []
        self.finished: list[str] = []
        self.skipped: list[str] = []  # live in another harness process

    def _print(self, text: str) -> None:
        if self.progress:
            progress_output.write(text, self.out)
        else:
            print(text, file=self.out, flush=True)

    def _launch(self, run_dir: Path, spec: RunSpec) -> _Active:
        key = run_key(self.campaign, run_dir)
        log = solver_log_path(run_dir, spec)
        offset = log.stat().st_size if log.exists() else 0
        with open(run_dir / TASK_LOG, "ab") as task_log:
            proc = subprocess.Popen(
                [sys.executable, "-m", "harness.execution.task", str(run_dir),
                 "--campaign", str(self.campaign)],
                stdout=task_log, stderr=subprocess.STDOUT, cwd=run_dir,
            )
        bar = None
        if self.progress:
            bar = progress_output.Progress(spec.end_time, key, unit="s", initial=latest_written_time(run_dir),
                                           bar_format=_bar_format(), leave=False, file=self.out)
        return _Active(run_dir, key, spec, proc, LogWatcher(log, offset=offset), bar)

    def _finish(self, active: _Active) -> None:
        if active.bar is not None:
            active.bar.close()
        state = load_run_state(active.run_dir)
        if state.state == RunState.finished:
            self.finished.append(active.key)
            self._print(f"{active.key}: finished ({state.wall_time_s:.1f} s wall)")
            return
        if active.proc.returncode == job_lock.BUSY_EXIT:
            # another task took the folder between our check and this task's start
            self.skipped.append(active.key)
            self._print(f"{active.key}: {_last_line(active.run_dir / TASK_LOG)}; skipped")
            return
        if state.state == RunState.running:
            # The task process died before it could record anything (e.g. killed, or a
            # disk so full that not even its reserve was enough: disk.py).
            state.state = RunState.failed
            state.failure = (disk.full_disk_line(active.run_dir, latest_written_time(active.run_dir))
                             if disk.is_full(active.run_dir)
                             else f"task process ended with status {active.proc.returncode}")
            state.log_tail = log_tail(active.run_dir / TASK_LOG)
            state.ended = now_iso()
            try:
                save_run_state(active.run_dir, state)
                update_manifest(self.campaign, _set_failed(active.key, state.failure, state.log_tail))
            except OSError as err:  # the outcome is printed below all the same
                if not disk.is_no_space(err):
                    raise
        self.failed.append(active.key)
        tail = (state.log_tail or "").rstrip()
        indented = "\n".join(f"    {line}" for line in tail.splitlines())
        self._print(f"{active.key}: FAILED: {state.failure}\n  last lines of its log:\n{indented}")

    def run(self) -> bool:
        """Run every unfinished run; True when all of them finished."""
        todo = [r for r in self.run_dirs if not _is_finished(r)]
        for run_dir in list(todo):
            # One job, one owner (job_lock.py): a folder whose job is alive under another
            # task is left alone; an orphaned job of a killed harness is stopped first.
            try:
                lock = job_lock.acquire(run_dir)
            except job_lock.RunBusy as err:
                self._print(f"{run_key(self.campaign, run_dir)}: {err}; skipped")
                todo.remove(run_dir)
                self.skipped.append(run_key(self.campaign, run_dir))
                continue
            lock.release()
            for message in lock.messages:
                self._print(message)
        specs = {r: load_run_spec(r) for r in todo}
        todo.sort(key=lambda r: -(specs[r].estimated_cost_s or 0.0))
        done_before = len(self.run_dirs) - len(todo)
        campaign_bar = None
        if self.progress:
            campaign_bar = progress_output.Progress(len(self.run_dirs), "campaign", unit="run",
                                                    initial=done_before, position=0, file=self.out)
        active: list[_Active] = []
        previous = signal.signal(signal.SIGTERM, _raise_keyboard_interrupt)
        try:
            while todo or active:
                used = sum(a.spec.np for a in active)
                while todo and (not active or used + specs[todo[0]].np <= self.cores):
                    run_dir = todo.pop(0)
                    active.append(self._launch(run_dir, specs[run_dir]))
                    used += specs[run_dir].np
                time.sleep(POLL_S)
                for a in list(active):
                    a.watcher.poll()
                    if a.bar is not None and a.watcher.sim_time is not None:
                        a.bar.advance_to(a.watcher.sim_time)
                    if a.proc.poll() is not None:
                        active.remove(a)
                        self._finish(a)
                        if campaign_bar is not None:
                            campaign_bar.update(1)
        except KeyboardInterrupt:
            for a in active:
                if a.proc.poll() is None:
                    a.proc.terminate()
            for a in active:
                a.proc.wait()
            raise
        finally:
            signal.signal(signal.SIGTERM, previous)
            if campaign_bar is not None:
                campaign_bar.close()
            try:
                update_manifest(self.campaign, _set_ended)
            except OSError as err:  # a full disk: each run's outcome is already said
                if not disk.is_no_space(err):
                    raise
        return not self.failed


def _last_line(path: Path) -> str:
    lines = (log_tail(path, 1) or "").strip().splitlines()
    return lines[-1] if lines else f"task exited with status {job_lock.BUSY_EXIT} (busy)"


def _raise_keyboard_interrupt(_signum: int, _frame: object) -> None:
    raise KeyboardInterrupt


def _set_ended(manifest: Manifest | None) -> Manifest:
    assert manifest is not None
    manifest.ended = now_iso()
    return manifest


def _set_failed(key: str, failure: str, tail: str | None) -> Callable[[Manifest | None], Manifest]:
    def change(manifest: Manifest | None) -> Manifest:
        assert manifest is not None
        record = manifest.runs[key]
        record.state = RunState.failed
        record.failure = failure
        record.log_tail = tail
        record.ended = now_iso()
        return manifest

    return change
