"""harness/verification/solver.py stops a solver that hangs with its output still open
(issue 21): a real child process that prints a time line and then sleeps, run with a
short timeout. Before, the output was read to its end before the wait, so the timeout
could not fire and the check waited for the child's whole sleep."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

from harness.verification.solver import SolverFailed, _run_logged

# Prints like a solver, writes its pid, then hangs with stdout open for 60 s, 30 times the
# timeout given: a run that ends on its own, so that without a working timeout the call
# returns normally after it and the test fails on its assertion, not on a time limit.
HANGING = ("import os, sys, time; print('Time = 0.001', flush=True); "
           "open(sys.argv[1], 'w').write(str(os.getpid())); time.sleep(60)")


@pytest.mark.timeout(300)
def test_a_hung_solver_is_stopped_at_its_timeout(tmp_path: Path) -> None:
    """Caught when the wait goes back after the output loop (as before issue 21): the call
    then returns when the child ends after its 60 s, exit 0, and pytest.raises fails with
    "DID NOT RAISE SolverFailed"."""
    pid_file = tmp_path / "pid"
    with pytest.raises(SolverFailed, match=r"ran past 2\.0 s in .*: stopped") as failure:
        _run_logged([sys.executable, "-c", HANGING, str(pid_file)], tmp_path, tmp_path / "log.hang", 0.01, 2.0,
                    "hang")
    assert "ran past 2.0 s" in str(failure.value)
    assert (tmp_path / "log.hang").read_text().startswith("Time = 0.001")  # its output reached the log
    pid = int(pid_file.read_text())
    with pytest.raises(ProcessLookupError):  # the child is gone (killed and reaped), not left sleeping
        os.kill(pid, 0)


@pytest.mark.timeout(300)
def test_a_failing_command_still_reports_its_exit_status_and_log_tail(tmp_path: Path) -> None:
    with pytest.raises(SolverFailed, match=r"failed \(exit 3\)(.|\n)*FOAM FATAL ERROR"):
        _run_logged([sys.executable, "-c", "print('FOAM FATAL ERROR: stand-in'); raise SystemExit(3)"], tmp_path,
                    tmp_path / "log.fail", None, 60.0, "fail")
