"""A full disk is a clear failure, not a corrupt run (issue 22).

The smallest run of the smoke tier (Goldschmidt X1_0.25 seed 1, 1647 particles, 50 ms,
writes at 25 and 50 ms, 1 rank) is run three times through `harness run`, each
campaign on a tmpfs the test mounts (root only; skipped, saying why, where mount is
not allowed):

1. the reference, uninterrupted, on a tmpfs with room to spare; the space it used and
   the size of its last write (the 50 ms gas folder and DEM restart, in tmpfs pages)
   give
2. a tmpfs that fills half-way through the 50 ms write (plus the task's reserve,
   harness/execution/disk.py): `harness run` must end with one line naming that
   file system, record the run failed, and leave the 25 ms write resumable, byte for
   byte the reference's;
3. after `mount -o remount,size=...` the same `harness run` resumes it from 25 ms to
   the end, with every monitor sample the reference's.

Measured before the fix (2026-12-24, commit 064bcee): the solver stopped with "FOAM
FATAL IO ERROR: error in IOstream .../0.05/U" (no word of the disk), the task could
not record the failure (harness-run.json stayed "running") and `harness run` ended in
a chain of OSError tracebacks from its own manifest writes.

Tolerance of the resumed samples: that of tests/test_restart_solver.py (a resumed run
reads its gas fields from ASCII with 12 digits and LIGGGHTS rebuilds its neighbour
lists: 1e-9 relative).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from harness.execution.disk import RESERVE_BYTES
from harness.execution.run_state import latest_written_time, load_run_state

pytestmark = pytest.mark.integration

REPO_ROOT = Path(__file__).resolve().parent.parent
CASE, RUN = "goldschmidt", "X1_0.25_seed1"
END_TIME, FIRST_WRITE = 0.05, 0.025  # cases/goldschmidt/spec.yaml, smoke tier
PAGE = 4096
ROOMY = 64 * 1024 * 1024
RESUME_RTOL, RESUME_ATOL = 1e-9, 1e-12


def _solver_built() -> bool:
    from harness.toolchain_env import user_appbin

    return (user_appbin() / "cfdDemFoam").is_file()


@pytest.fixture
def tmpfs() -> Iterator[Callable[[Path, int], Path]]:
    """mount(path, bytes): a tmpfs of that size at path, unmounted after the test."""
    mounted: list[Path] = []

    def mount(path: Path, size: int) -> Path:
        path.mkdir(parents=True, exist_ok=True)
        if os.geteuid() != 0:
            pytest.skip("mounting a tmpfs needs root (the full-disk test fills a small file system)")
        proc = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={size}", "tmpfs", str(path)],
                              capture_output=True, text=True)
        if proc.returncode != 0:
            pytest.skip(f"cannot mount a tmpfs here: {proc.stderr.strip()}")
        mounted.append(path)
        return path

    yield mount
    for path in reversed(mounted):
        subprocess.run(["umount", str(path)], check=False)


def _harness_run(campaign: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "harness", "run", "--tier", "smoke", "--case", CASE, "--run", RUN,
                           "--np", "1", "--campaign", str(campaign), "--no-calibration", "--no-progress"],
                          cwd=REPO_ROOT, capture_output=True, text=True, timeout=1800)


def _used(path: Path) -> int:
    st = os.statvfs(path)
    return (st.f_blocks - st.f_bfree) * st.f_frsize


def _pages(path: Path) -> int:
    """What a file or folder takes on a tmpfs: whole pages per file."""
    files = [path] if path.is_file() else [p for p in path.rglob("*") if p.is_file()]
    return sum(-(-p.stat().st_size // PAGE) * PAGE for p in files)


def _monitors(run_dir: Path) -> dict[str, pd.DataFrame]:
    return {p.name: pd.read_csv(p) for p in sorted((run_dir / "monitors").glob("*.csv"))}


@pytest.mark.skipif(not _solver_built(), reason="cfdDemFoam not built (coupling/Allwmake)")
@pytest.mark.timeout(3600)
def test_a_full_disk_fails_in_one_line_and_resumes_to_the_same_samples(
        tmp_path: Path, tmpfs: Callable[[Path, int], Path]) -> None:
    # 1. the reference
    ref_disk = tmpfs(tmp_path / "ref-disk", ROOMY)
    ref = _harness_run(ref_disk / "campaign")
    assert ref.returncode == 0, ref.stdout + ref.stderr
    ref_run = ref_disk / "campaign" / CASE / RUN
    assert latest_written_time(ref_run) == pytest.approx(END_TIME)
    last_write = _pages(ref_run / f"{END_TIME:g}") + _pages(ref_run / "dem" / "restart" / f"{END_TIME:g}.restart")
    size = (_used(ref_disk) - last_write // 2 + RESERVE_BYTES) // PAGE * PAGE

    # 2. the same run on a disk that fills during its last write
    disk = tmpfs(tmp_path / "small-disk", size)
    full = _harness_run(disk / "campaign")
    output = (full.stdout + full.stderr).strip().splitlines()
    print(f"tmpfs of {size} bytes (reference used {_used(ref_disk)}, last write {last_write}):",
          *output[-3:], sep="\n  ", flush=True)
    assert full.returncode == 1, "\n".join(output)
    assert "Traceback" not in full.stderr, full.stderr
    line = full.stdout.strip().splitlines()[-1]  # what `harness run` ends with
    assert "disk full" in line and str(disk) in line and "tmpfs" in line, line
    assert f"t = {FIRST_WRITE:g} s is kept" in line, line
    run_dir = disk / "campaign" / CASE / RUN
    state = load_run_state(run_dir)
    assert state.state == "failed" and state.failure is not None and state.failure in line, state
    # its last complete write is resumable and is the reference's, byte for byte
    assert latest_written_time(run_dir) == pytest.approx(FIRST_WRITE)
    for name in ("U", "p", "phi", "voidfraction"):
        assert (run_dir / f"{FIRST_WRITE:g}" / name).read_bytes() == (ref_run / f"{FIRST_WRITE:g}" / name).read_bytes()
    restart = Path("dem") / "restart" / f"{FIRST_WRITE:g}.restart"
    assert (run_dir / restart).read_bytes() == (ref_run / restart).read_bytes()
    assert not (run_dir / "harness-reserve").exists()

    # 3. space freed: the same command resumes it to the reference's samples
    subprocess.run(["mount", "-o", f"remount,size={ROOMY}", str(disk)], check=True)
    resumed = _harness_run(disk / "campaign")
    assert resumed.returncode == 0, resumed.stdout + resumed.stderr
    assert load_run_state(run_dir).state == "finished" and load_run_state(run_dir).attempts == 2
    log = (run_dir / "log.cfdDemFoam").read_text()
    assert f"segment starts at t = {FIRST_WRITE!r}" in log
    ref_monitors, monitors = _monitors(ref_run), _monitors(run_dir)
    assert list(monitors) == list(ref_monitors) and monitors
    for name, expected in ref_monitors.items():  # up to the kept write: the reference's rows, exactly
        got = monitors[name]
        assert list(got.columns) == list(expected.columns), name
        kept = expected["time"] <= FIRST_WRITE * (1 + 1e-9)
        assert got[got["time"] <= FIRST_WRITE * (1 + 1e-9)].equals(expected[kept]), name
        assert len(got) == len(expected), name
    worst = 0.0
    for name, expected in ref_monitors.items():  # after it: the resumed run's samples
        got = monitors[name]
        # the same sample times: the resumed run takes the uninterrupted run's gas
        # steps (it starts from the free-running step of <time>/uniform/gasStepControl;
        # from uniform/time's deltaT, the step shortened to land on the write, the
        # samples were up to 1.1e-4 s apart, measured 2026-12-25 at 0170329)
        np.testing.assert_allclose(got["time"].to_numpy(), expected["time"].to_numpy(), rtol=0, atol=1e-12,
                                   err_msg=f"{name}: resumed sample times")
        a, b = got.to_numpy(float), expected.to_numpy(float)
        np.testing.assert_allclose(a, b, rtol=RESUME_RTOL, atol=RESUME_ATOL, err_msg=name)
        scale = np.maximum(np.abs(b), RESUME_ATOL)
        worst = max(worst, float(np.nanmax(np.abs(a - b) / scale)))
    print(f"resumed samples vs reference: largest relative difference {worst:.3g}", flush=True)
    shutil.rmtree(disk / "campaign")  # before the unmount
