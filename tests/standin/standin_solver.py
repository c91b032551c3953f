"""TEST-ONLY stand-in for the coupled CFD-DEM solver. It computes no physics.

From the harness's point of view it behaves like the coupled solver of
contracts/RUN_FOLDER.md, so that execution, resume and Slurm can be tested without
the solver or OpenFOAM: run in a run folder, it reads ``system/controlDict``
(endTime, deltaT, writeInterval; endTime falls back to run.json's end_time) and the
monitors of ``run.json``, starts from the latest time with its DEM restart and a
complete time folder, advances in steps printing OpenFOAM's ``Courant Number`` and
``Time = <t>`` lines, appends one row to each monitor CSV (the columns of its
type, monitor_columns) at each multiple of its
interval, writes a DEM restart file, then a time folder and its completion marker
(the solver's write order) at each multiple of the write interval, sleeps a little
per step so tests can interrupt it, writes timing.json and exits 0 at the end.

It does NOT cut monitor rows back on restart: that is the harness's job, which the
resume test checks.

Failure options for tests: ``--crash-at T`` (exit 1, or ``--crash-signal`` to die by
SIGSEGV), ``--nan-at T`` (prints nan residuals and keeps going, as a diverging
solver does), ``--courant-at T`` (prints a Courant number blow-up), ``--fatal-at T``
(prints a FOAM FATAL ERROR and exits 1). ``--prepare`` stands in for
blockMesh/decomposePar: it records each call in ``prepare-calls.txt``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import signal
import sys
import time
from pathlib import Path


def _control(text: str, key: str) -> float | None:
    match = re.search(rf"^\s*{key}\s+([^;\s]+)\s*;", text, re.MULTILINE)
    return float(match.group(1)) if match else None


def _time_name(t: float) -> str:
    return f"{t:.6g}"  # OpenFOAM's default writePrecision 6, general format


def _latest_time(case: Path) -> float:
    """The latest time with its DEM restart and a complete gas folder (the harness
    removes incomplete later ones before it relaunches)."""
    latest = 0.0
    for folder in (case, case / "processor0"):
        if not folder.is_dir():
            continue
        for entry in folder.iterdir():
            try:
                value = float(entry.name)
            except ValueError:
                continue
            complete = (entry / "uniform" / "writeComplete").is_file() and (
                case / "dem" / "restart" / f"{entry.name}.restart").is_file()
            if entry.is_dir() and complete and value > latest:
                latest = value
    return latest


def _write_time_folder(case: Path, t: float, step: int) -> None:
    """The coupled solver's order: DEM restart (.tmp, renamed), gas folder, marker."""
    name = _time_name(t)
    restart = case / "dem" / "restart"
    restart.mkdir(parents=True, exist_ok=True)
    tmp = restart / f"{name}.restart.tmp"
    tmp.write_text(f"step {step}\n")
    os.replace(tmp, restart / f"{name}.restart")
    folder = case / name
    (folder / "uniform").mkdir(parents=True, exist_ok=True)
    (folder / "U").write_text(f"// stand-in field at time {name}, step {step}\n")
    (folder / "uniform" / "writeComplete").write_text("complete\n")


def _sample(t: float, column: int) -> float:
    return 0.4 + 0.1 * math.sin(7.0 * t + column)


def monitor_columns(monitor: dict, particle_types: list[dict]) -> list[str]:
    """The value columns of contracts/RUN_FOLDER.md ("Monitor CSVs") for a run.json monitor
    of a known type with its boxes, types or field; otherwise two plain value columns."""
    kind, n_boxes = monitor.get("type"), len(monitor.get("boxes") or [])
    if kind == "gasVolumeFraction":
        return [f"eps_{k}" for k in range(n_boxes or 2)]  # two boxes when none are given
    if kind == "particleVelocity" and n_boxes:
        return [f"{c}_{k}" for k in range(n_boxes) for c in ("n", "ux", "uy", "uz")]
    if kind == "particleTypeHeight" and particle_types:
        return [f"{c}_{p['type']}" for p in particle_types for c in ("n", "ymean")]
    if kind == "particleScalarMean" and monitor.get("field"):
        return ["n", f"mean_{monitor['field']}"]
    return ["value_0", "value_1"]


def _row(t: float, columns: list[str]) -> str:
    """Counts (`n...`) are a whole number of particles; every other value varies smoothly."""
    return ",".join("6" if c == "n" or c.startswith("n_") else f"{_sample(t, k):.6g}" for k, c in enumerate(columns))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--prepare", action="store_true", help="stand in for blockMesh")
    parser.add_argument("--step-sleep", type=float, default=0.01, help="wall seconds per step")
    parser.add_argument("--crash-at", type=float)
    parser.add_argument("--crash-signal", action="store_true")
    parser.add_argument("--nan-at", type=float)
    parser.add_argument("--courant-at", type=float)
    parser.add_argument("--fatal-at", type=float)
    args = parser.parse_args(argv)
    case = Path.cwd()

    if args.prepare:
        with open(case / "prepare-calls.txt", "a") as f:
            f.write(f"prepare {time.time()}\n")
        print("stand-in prepare: mesh written")
        return 0

    run = json.loads((case / "run.json").read_text())
    control = (case / "system" / "controlDict").read_text()
    dt = _control(control, "deltaT")
    write_interval = _control(control, "writeInterval")
    end_time = _control(control, "endTime") or float(run["end_time"])
    if dt is None or write_interval is None:
        print("stand-in: controlDict needs deltaT and writeInterval", file=sys.stderr)
        return 2
    n_end = round(end_time / dt)
    write_every = round(write_interval / dt)
    monitors = [(m, round(float(m["interval"]) / dt)) for m in run.get("monitors", [])]
    columns = {m["name"]: monitor_columns(m, run.get("particle_types") or []) for m, _ in monitors}

    start_time = _latest_time(case)
    step = round(start_time / dt)
    print(f"stand-in solver: startTime {_time_name(start_time)}, endTime {end_time:g}")
    print("Starting time loop\n", flush=True)
    for monitor, _ in monitors:
        path = case / monitor["file"]
        path.parent.mkdir(parents=True, exist_ok=True)
        if not path.exists() or path.stat().st_size == 0:
            path.write_text(",".join(["time", *columns[monitor["name"]]]) + "\n")

    t_wall = time.monotonic()
    started_epoch = time.time()
    while step < n_end:
        step += 1
        t = step * dt
        diverging = args.courant_at is not None and t >= args.courant_at - 1e-12
        max_co = 3.2e4 if diverging else 0.45
        print(f"Courant Number mean: {max_co / 4:g} max: {max_co:g}")
        print(f"Time = {_time_name(t)}\n")
        residual = "nan" if args.nan_at is not None and t >= args.nan_at - 1e-12 else "1e-05"
        print(f"standinSolve:  Solving for p, Initial residual = {residual}, No Iterations 3")
        print(f"ExecutionTime = {time.monotonic() - t_wall:.2f} s\n", flush=True)
        if args.fatal_at is not None and t >= args.fatal_at - 1e-12:
            print("\n--> FOAM FATAL ERROR:\nstand-in fatal error requested\n", flush=True)
            return 1
        if args.crash_at is not None and t >= args.crash_at - 1e-12:
            if args.crash_signal:
                os.kill(os.getpid(), signal.SIGSEGV)
            print("stand-in: crashing as requested", file=sys.stderr, flush=True)
            return 1
        for monitor, every in monitors:
            if step % every == 0:
                with open(case / monitor["file"], "a") as f:
                    f.write(f"{_time_name(t)},{_row(t, columns[monitor['name']])}\n")
        if step % write_every == 0 or step == n_end:
            _write_time_folder(case, t, step)
        time.sleep(args.step_sleep)

    (case / "timing.json").write_text(
        json.dumps({"dem_s": 0.0, "gas_s": 0.0, "coupling_s": 0.0, "io_s": 0.0,
                    "wall_s": time.monotonic() - t_wall, "standin": True,
                    "started_epoch": started_epoch, "ended_epoch": time.time()})
    )
    print("End\n", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
