"""Running cfdDemFoam on a verification run folder and reading what it writes
(monitor CSVs, OpenFOAM function-object output)."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import threading
from pathlib import Path
from typing import TextIO

import numpy as np
import pandas as pd

from contracts.run_manifest import read_run_manifest, runnable_problem
from harness.toolchain_env import foam_environment, user_appbin
from harness.progress import Progress

SOLVER = "cfdDemFoam"
TIME_LINE = re.compile(r"^Time = (\S+)")


class SolverMissing(RuntimeError):
    """cfdDemFoam is not built yet (coupling/platforms/*/bin/cfdDemFoam)."""


class SolverFailed(RuntimeError):
    """A command of a verification run failed; the message has the log tail."""


def solver_path() -> Path:
    path = user_appbin() / SOLVER
    if not path.is_file():
        raise SolverMissing(f"{path} not built (coupling/Allwmake)")
    return path


def _copy_output(proc: subprocess.Popen[str], out: TextIO, bar: Progress | None) -> None:
    """The child's output into its log (and the progress bar), until the child closes it."""
    assert proc.stdout is not None
    for line in proc.stdout:
        out.write(line)
        m = TIME_LINE.match(line)
        if m and bar is not None:
            try:
                bar.advance_to(float(m.group(1)))
            except ValueError:
                pass


def _stop(proc: subprocess.Popen[str]) -> None:
    """SIGKILL the child's process group (it was started in its own session, so the group is
    the child and what it started: mpirun and its ranks), never anything else."""
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    proc.wait()


def _run_logged(cmd: list[str], cwd: Path, log: Path, end_time: float | None, timeout_s: float, label: str) -> None:
    """Run ``cmd`` with its output in ``log``; SolverFailed when it fails or runs past ``timeout_s``.

    The output is copied by a thread, and the timeout is the wait of this one: a solver
    that hangs with its output open (printed, then stuck in a solve or an MPI wait) is
    stopped at the timeout. Reading the output to its end before waiting, as this did
    before, waited for ever on such a solver (issue 21).
    """
    env = foam_environment()
    with log.open("w") as out, subprocess.Popen(
        cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True
    ) as proc:
        bar = None if end_time is None else Progress(
            end_time, label, unit="s", leave=False,
            bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.4g}/{total:.4g} s [{elapsed}<{remaining}]")
        reader = threading.Thread(target=_copy_output, args=(proc, out, bar), daemon=True)
        reader.start()
        try:
            proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            _stop(proc)
            reader.join(timeout=10.0)
            raise SolverFailed(f"{' '.join(cmd)} ran past {timeout_s} s in {cwd}: stopped (log {log})") from None
        finally:
            if proc.poll() is None:  # an exception other than the timeout (Ctrl-C): do not leave it running
                _stop(proc)
            reader.join(timeout=10.0)
            if bar is not None:
                bar.close()
    if proc.returncode != 0:
        tail = log.read_text(errors="replace")[-3000:]
        raise SolverFailed(f"{' '.join(cmd)} failed (exit {proc.returncode}) in {cwd}:\n{tail}")


def run_case(folder: Path, timeout_s: float = 170.0, label: str | None = None) -> None:
    """Run the run.json prepare and solve commands in the folder."""
    solver_path()
    manifest = read_run_manifest(folder)
    assert manifest.commands is not None and manifest.end_time is not None, runnable_problem(manifest)
    for cmd in manifest.commands.prepare:
        _run_logged(cmd, folder, folder / f"log.{cmd[0]}", None, 120.0, cmd[0])
    for cmd in manifest.commands.solve:
        _run_logged(cmd, folder, folder / f"log.{SOLVER}", manifest.end_time, timeout_s,
                    label or folder.name)


def read_monitor(folder: Path, name: str) -> pd.DataFrame:
    path = folder / "monitors" / f"{name}.csv"
    if not path.is_file():
        raise SolverFailed(f"solver wrote no monitor {path}")
    return pd.read_csv(path, na_values=["nan"])


def read_function_object(folder: Path, name: str, filename: str) -> np.ndarray:
    """Rows (time, values...) of postProcessing/<name>/<t0>/<filename>, all start
    times concatenated (a resumed run starts a new folder)."""
    base = folder / "postProcessing" / name
    files = sorted(base.glob(f"*/{filename}"), key=lambda p: float(p.parent.name))
    if not files:
        raise SolverFailed(f"no function-object output {base}/*/{filename}")
    rows = []
    for f in files:
        for line in f.read_text().splitlines():
            if not line.strip() or line.lstrip().startswith("#"):
                continue
            rows.append([float(v) for v in line.replace("(", " ").replace(")", " ").split()])
    return np.array(rows)


def probes_block(name: str, field: str, points: list[tuple[float, float, float]]) -> str:
    pts = " ".join("(" + " ".join(f"{c:.10g}" for c in p) + ")" for p in points)
    return f"""    {name}
    {{
        type            probes;
        libs            ("libsampling.so");
        writeControl    timeStep;
        writeInterval   1;
        fields          ({field});
        probeLocations  ({pts});
    }}
"""


def patch_average_block(name: str, field: str, patch: str) -> str:
    return f"""    {name}
    {{
        type            surfaceFieldValue;
        libs            ("libfieldFunctionObjects.so");
        writeControl    timeStep;
        writeInterval   1;
        log             false;
        writeFields     false;
        regionType      patch;
        name            {patch};
        operation       areaAverage;
        fields          ({field});
    }}
"""


def time_window_mean(rows: np.ndarray, t0: float, t1: float, column: int = 1) -> float:
    """Time-weighted mean of a step-wise sampled column over [t0, t1]."""
    t = rows[:, 0]
    sel = (t > t0) & (t <= t1)
    if np.count_nonzero(sel) < 2:
        raise SolverFailed(f"fewer than 2 samples in [{t0}, {t1}]")
    ts, vs = t[sel], rows[sel, column]
    w = np.diff(np.concatenate([[max(t0, ts[0] - (ts[1] - ts[0]))], ts]))
    return float(np.sum(w * vs) / np.sum(w))


def read_internal_field(path: Path) -> np.ndarray:
    """internalField of an ascii OpenFOAM volScalarField/volVectorField file:
    (n,) or (n, 3); a `uniform` value comes back as one row."""
    text = path.read_text()
    m = re.search(r"internalField\s+nonuniform\s+List<(scalar|vector)>\s*(\d+)\s*\((.*?)\)\s*;", text, re.S)
    if m:
        body = m.group(3).replace("(", " ").replace(")", " ")
        values = np.array(body.split(), dtype=float)
        return values.reshape(int(m.group(2)), 3) if m.group(1) == "vector" else values
    m = re.search(r"internalField\s+uniform\s+(\([^)]*\)|\S+);", text)
    if not m:
        raise SolverFailed(f"no internalField in {path}")
    return np.array(m.group(1).strip("()").split(), dtype=float)[None, :]


def block_cell_index(i: int, j: int, k: int, nx: int, ny: int) -> int:
    """Cell label of a single-block blockMesh box (x fastest, then y, then z)."""
    return i + nx * (j + ny * k)
