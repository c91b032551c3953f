"""Execute one run: the single code path behind ``harness run`` and ``harness submit``.

``python -m harness.execution.task <run folder> [--campaign DIR]`` runs the prepare
steps once (recorded in the run's ``harness-run.json``), removes the parts of a
write a kill left incomplete, cuts the monitor CSVs back to the restart time, runs the solve commands with their output in ``log.<solver>``
while watching that log for divergence, and records the outcome in the run's state
file and, with ``--campaign``, in the campaign manifest. The local runner starts one
such process per run; a Slurm array task runs the same command on its node.

Exit status: 0 finished (or already finished), 1 failed, 2 bad run folder.
"""

from __future__ import annotations

import argparse
import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Mapping
from pathlib import Path

from harness.execution import disk, job_lock, segments
from harness.execution.campaign_manifest import Manifest, RunState, now_iso, update_manifest, update_run
from harness.execution.logwatch import LogWatcher, log_tail
from harness.execution.resume import discard_incomplete_writes, truncate_monitors
from harness.execution.run_state import (
    RunFolderError,
    RunSpec,
    RunStateFile,
    latest_written_time,
    load_run_spec,
    load_run_state,
    run_key,
    save_run_state,
    solver_log_path,
)

LOG_TAIL_LINES = 30
POLL_S = 0.25
# After asking a solver (mpirun) to stop, wait this long before killing it and every
# process of its job (harness/execution/job_lock.py): no rank is alive 10 s later.
TERMINATE_GRACE_S = job_lock.STOP_GRACE_S
# The shell's status for "command not found", for a command that could not start.
COMMAND_NOT_STARTED = 127



CPU_TIME_FILE = segments.CPU_TIME_FILE


def _children_cpu_s() -> float:
    """CPU seconds of the finished child processes (prepare and solve; mpirun waits for its ranks)."""
    import resource

    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime

class Interrupted(Exception):
    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum


def _raise_interrupted(signum: int, _frame: object) -> None:
    raise Interrupted(signum)


def _describe_exit(returncode: int) -> str:
    if returncode < 0:
        try:
            return f"killed by signal {signal.Signals(-returncode).name}"
        except ValueError:
            return f"killed by signal {-returncode}"
    return f"exit status {returncode}"


def _stop(proc: subprocess.Popen[bytes], run_dir: Path | None = None) -> None:
    """SIGTERM to the command (mpirun forwards it to its ranks), SIGKILL after the
    grace time; then every process of the run folder's job still alive (a rank that
    outlived mpirun) is stopped the same way."""
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(TERMINATE_GRACE_S)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    if run_dir is not None:
        job_lock.stop_job(run_dir, grace_s=2.0)


def _job_id() -> str | None:
    array_job = os.environ.get("SLURM_ARRAY_JOB_ID")
    if array_job:
        return f"{array_job}_{os.environ.get('SLURM_ARRAY_TASK_ID', '')}"
    return os.environ.get("SLURM_JOB_ID")


class RunExecutor:
    """Runs one run folder once through (prepare if needed, then solve)."""

    def __init__(
        self,
        run_dir: Path,
        campaign: Path | None = None,
        env: Mapping[str, str] | None = None,
    ) -> None:
        self.run_dir = Path(run_dir).resolve()
        self.campaign = Path(campaign).resolve() if campaign is not None else None
        self.spec: RunSpec = load_run_spec(self.run_dir)
        self.state: RunStateFile = load_run_state(self.run_dir)
        self._env = env
        self._prior: segments.Prior | None = None

    # --- bookkeeping -------------------------------------------------------
    def _record(self, **manifest_fields: object) -> None:
        save_run_state(self.run_dir, self.state)
        if self.campaign is not None:
            update_run(
                self.campaign,
                run_key(self.campaign, self.run_dir),
                case=self.spec.case,
                run_id=self.spec.run_id,
                np=self.spec.np,
                **{**self.state.last_attempt(), "wall_time_s": round(self.state.wall_time_s, 3)},
                **manifest_fields,
            )

    def _environment(self) -> dict[str, str]:
        if self._env is not None:
            return dict(self._env)
        from harness.toolchain_env import foam_environment

        return foam_environment()

    # --- steps -------------------------------------------------------------
    def _run_logged(
        self, command: list[str], log: Path, env: Mapping[str, str], append: bool
    ) -> tuple[int, str | None, int]:
        """Run a command with its output in ``log``; returns (returncode, what went
        wrong besides the exit status (divergence, could not start) or None, byte
        offset where this command's output starts)."""
        mode = "ab" if append else "wb"
        with open(log, mode) as out:
            start = out.tell()
            out.write(
                f"// harness: {' '.join(command)} (attempt {self.state.attempts}, "
                f"{now_iso()}, host {socket.gethostname()})\n".encode()
            )
            out.flush()
            watcher = LogWatcher(log, offset=out.tell())
            try:
                # Its own session: a kill of the harness's process group does not reach
                # mpirun, which instead gets SIGTERM when this task dies (even by SIGKILL)
                # and stops its ranks; every process of the job carries the run folder in
                # its environment, so what outlives that is found (job_lock.py).
                proc = subprocess.Popen(
                    command, cwd=self.run_dir, env=job_lock.job_environment(self.run_dir, dict(env)),
                    stdout=out, stderr=subprocess.STDOUT, start_new_session=True,
                    preexec_fn=job_lock.die_with_parent,  # noqa: PLW1509 - the task is single-threaded
                )
            except OSError as err:  # not found / not executable: say so in the log
                out.write(f"harness: cannot start {command[0]}: {err.strerror} "
                          "(not built or not on PATH? see coupling/Allwmake)\n".encode())
                return COMMAND_NOT_STARTED, f"cannot start {command[0]}: {err.strerror}", start
            try:
                while proc.poll() is None:
                    time.sleep(POLL_S)
                    watcher.poll()
                    if watcher.divergence is not None:
                        _stop(proc, self.run_dir)
                        break
                watcher.poll()
            except BaseException:
                _stop(proc, self.run_dir)
                raise
        problem = f"diverged: {watcher.divergence}" if watcher.divergence is not None else None
        return proc.returncode, problem, start

    def _fail(self, reason: str, log: Path, start: int, exit_status: int | None) -> None:
        self.state.state = RunState.failed
        self.state.failure = reason
        self.state.exit_status = exit_status
        self.state.log_tail = log_tail(log, LOG_TAIL_LINES, start)

    def _prepare(self, env: Mapping[str, str]) -> bool:
        for command in self.spec.commands.prepare:
            log = self.run_dir / f"log.{Path(command[0]).name}"
            rc, problem, start = self._run_logged(command, log, env, append=False)
            if rc != 0:
                reason = problem or _describe_exit(rc)
                self._fail(f"prepare step {command[0]}: {reason}", log, start, rc)
                return False
        self.state.prepared = True
        self.state.prepared_at = now_iso()
        save_run_state(self.run_dir, self.state)
        return True

    def _solve(self, env: Mapping[str, str]) -> bool:
        log = solver_log_path(self.run_dir, self.spec)
        # A kill between the DEM restart and the gas folder leaves a latest time
        # the solver cannot start from: remove it first, with a note in the log.
        notes = discard_incomplete_writes(self.run_dir)
        if notes:
            with open(log, "a", encoding="utf-8") as out:
                out.writelines(f"// harness: resume: {note}\n" for note in notes)
        restart = latest_written_time(self.run_dir)
        truncate_monitors(self.run_dir, self.spec, restart)
        for command in self.spec.commands.solve:
            with open(log, "a", encoding="utf-8") as out:  # where this segment's kept steps start
                out.write(segments.segment_start_line(restart))
            rc, problem, start = self._run_logged(command, log, env, append=True)
            if problem is None and rc == 0:
                continue
            # A full disk first: the solver's own message may not have reached the log
            # (it is on the same disk), or be a bare "FOAM FATAL IO ERROR" of a stream;
            # the free space says it (disk.py).
            if disk.is_full(self.run_dir) or disk.NO_SPACE in (log_tail(log, LOG_TAIL_LINES, start) or ""):
                self._fail(disk.full_disk_line(self.run_dir, latest_written_time(self.run_dir)), log, start, rc)
            else:
                self._fail(problem or f"solver {_describe_exit(rc)}", log, start, rc)
            return False
        missing = [p for p in self.spec.expected_outputs if not (self.run_dir / p).exists()]
        if missing:
            self._fail(f"solver exited 0 but wrote no {', '.join(missing)}", log, 0, 0)
            return False
        self.state.exit_status = 0
        return True

    def _account(self, finished: bool, exact: dict[int, dict[str, object]] | None = None) -> None:
        """cpu_time.json and timing.json: every segment of the run, added up (segments.py)."""
        try:
            segments.account(self.run_dir, self.spec.np, finished=finished,
                             latest_time=latest_written_time(self.run_dir), exact=exact,
                             log=solver_log_path(self.run_dir, self.spec), prior=self._prior)
        except OSError as err:  # bookkeeping must not fail the run
            print(f"harness task: cannot write {CPU_TIME_FILE}: {err}", file=sys.stderr)

    def execute(self) -> RunStateFile:
        if self.state.state == RunState.finished:
            return self.state
        # the attempts before this one, as harness-run.json has them: what a cpu_time.json
        # of the format before segments stands for (segments.Prior)
        self._prior = segments.Prior(self.state.attempts, self.state.wall_time_s)
        self.state.attempts += 1
        self.state.state = RunState.running
        self.state.started = now_iso()
        self.state.host = socket.gethostname()
        self.state.pid = os.getpid()
        self.state.ended = None
        self.state.failure = None
        self.state.log_tail = None
        self.state.exit_status = None
        try:
            self._record(job_id=_job_id())  # and the host, from the state (set above)
        except OSError as err:
            if not disk.is_no_space(err):
                raise
            return self._full_before_start()
        # room to record the outcome even if the solver fills the disk (disk.py)
        if not disk.write_reserve(self.run_dir) and disk.is_full(self.run_dir):
            return self._full_before_start()
        # a segment killed with its task (SIGKILL, a shutdown) is counted from its log now
        self._account(finished=False)
        t0, cpu0, epoch0 = time.monotonic(), _children_cpu_s(), time.time()
        previous = {s: signal.signal(s, _raise_interrupted) for s in (signal.SIGTERM, signal.SIGHUP)}
        # Ctrl-C / SIGINT stops the run even when the task inherited SIGINT ignored (a
        # runner started in the background with `&`, as CI and nohup jobs are: Python
        # then installs no KeyboardInterrupt handler, and the job would run on)
        previous[signal.SIGINT] = signal.signal(signal.SIGINT, signal.default_int_handler)
        try:
            env = self._environment()
            ok = (self.state.prepared or self._prepare(env)) and self._solve(env)
            if ok:
                self.state.state = RunState.finished
        except (Interrupted, KeyboardInterrupt) as err:
            self.state.state = RunState.failed
            self.state.failure = f"interrupted by {err or 'SIGINT'}"
            self.state.log_tail = log_tail(solver_log_path(self.run_dir, self.spec), LOG_TAIL_LINES)
            if isinstance(err, KeyboardInterrupt):
                raise
        except Exception as err:  # noqa: BLE001 - any error is this run's failure
            self.state.state = RunState.failed
            self.state.failure = (disk.full_disk_line(self.run_dir, latest_written_time(self.run_dir))
                                  if disk.is_no_space(err) else f"{type(err).__name__}: {err}")
        finally:
            # nothing of the job outlives its task (a rank that mpirun did not take down);
            # a second Ctrl-C or SIGTERM (the runner's, after the group's SIGINT) must not
            # cut this short
            sigint = signal.signal(signal.SIGINT, signal.SIG_IGN)
            for s in previous:
                signal.signal(s, signal.SIG_IGN)
            job_lock.stop_job(self.run_dir, grace_s=2.0)
            disk.release_reserve(self.run_dir)  # its room is for what follows
            signal.signal(signal.SIGINT, sigint)
            for s, handler in previous.items():
                signal.signal(s, handler)
            wall = time.monotonic() - t0
            self.state.wall_time_s += wall
            self._account(finished=self.state.state == RunState.finished, exact={self.state.attempts: {
                "wall_s": round(wall, 3), "wall_source": "harness",
                "cpu_s": round(_children_cpu_s() - cpu0, 3), "cpu_source": "harness",
                **({"solver": t} if (t := segments.fresh_solver_timing(self.run_dir, epoch0)) else {})}})
            self.state.ended = now_iso()
            try:
                self._record()
                if self.campaign is not None:
                    update_manifest(self.campaign, _close_if_done)
            except OSError as err:  # full even after the reserve: main() still prints the outcome
                if not disk.is_no_space(err):
                    raise
                print(f"harness task: cannot record the outcome: {err.strerror}", file=sys.stderr)
        return self.state

    def _full_before_start(self) -> RunStateFile:
        """The disk is full before the solver could start: say so; nothing is run."""
        disk.release_reserve(self.run_dir)
        self.state.state = RunState.failed
        self.state.failure = disk.full_disk_line(self.run_dir, latest_written_time(self.run_dir))
        self.state.ended = now_iso()
        try:
            self._record()
        except OSError as err:  # not even the state file: the line still goes to stderr
            if not disk.is_no_space(err):
                raise
        return self.state


def _close_if_done(manifest: Manifest | None) -> Manifest:
    """The campaign's end time is when its last run stops (as seen by the task that
    stopped last; with Slurm no other process is there to say it)."""
    assert manifest is not None
    if all(r.state in (RunState.finished, RunState.failed) for r in manifest.runs.values()):
        manifest.ended = now_iso()
    return manifest


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m harness.execution.task", description="execute one run folder"
    )
    parser.add_argument("run_dir", type=Path)
    parser.add_argument("--campaign", type=Path, help="campaign folder whose manifest to update")
    args = parser.parse_args(argv)
    try:
        executor = RunExecutor(args.run_dir, args.campaign)
    except RunFolderError as err:
        print(f"harness task: {err}", file=sys.stderr)
        return 2
    # One job, one owner: refuse a folder whose job is alive (nothing recorded), stop
    # an orphaned job of a killed harness, take over a stale lock (job_lock.py).
    try:
        lock = job_lock.acquire(executor.run_dir)
    except job_lock.RunBusy as err:
        print(f"harness task: {err}", file=sys.stderr, flush=True)
        return job_lock.BUSY_EXIT
    if lock.messages:
        with open(solver_log_path(executor.run_dir, executor.spec), "a", encoding="utf-8") as log:
            log.writelines(f"// harness: lock: {m}\n" for m in lock.messages)
        for m in lock.messages:
            print(f"harness task: {m}", file=sys.stderr, flush=True)
    try:
        state = executor.execute()
    finally:
        lock.release()
    name = f"{executor.spec.case}/{executor.spec.run_id}"
    if state.state == RunState.finished:
        print(f"{name}: finished ({state.wall_time_s:.1f} s wall in {state.attempts} attempt(s))")
        return 0
    print(f"{name}: FAILED: {state.failure}", file=sys.stderr)
    if state.log_tail:
        print(state.log_tail, file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())
