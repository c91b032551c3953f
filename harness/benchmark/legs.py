"""The four measured legs of `harness bench`. Each returns a LegResult with the
process wall time (setup included, as a user would see it) and what it stepped,
plus the CPU time its processes got: on a shared machine a leg whose ranks got
much less than np cores for its wall time was slowed by other work, and an MPI
rank that loses its core stalls the others at the next exchange (they busy-wait),
so a 2-rank leg on 2 shared cores is hit much harder than a 1-rank leg."""

from __future__ import annotations

import json
import os
import re
import resource
import shutil
import subprocess
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from contracts.run_manifest import read_run_manifest
from harness.benchmark import muller as bed
from harness.benchmark.dpmfoam import write_dpmfoam_case
from harness.run_folder.builder import build_run_folder
from harness.run_folder.options import DemAloneScript, RunFolderOptions
from harness.toolchain_env import foam_environment
from harness.verification.liggghts import run_liggghts
from harness.verification.solver import _run_logged, solver_path
from harness.verification.verification_case import run_folder_options, write_run_folder


def processor_grid(np_: int, nx: int, nz: int) -> tuple[int, int, int]:
    """(px, 1, pz) with px | nx and pz | nz, px as large as possible: beds sit at the
    bottom, so the split is across the width first, then the depth (the rule of
    harness.run_folder.generate.decomposition)."""
    for px in range(min(np_, nx), 0, -1):
        if np_ % px == 0 and nx % px == 0 and nz % (np_ // px) == 0:
            return px, 1, np_ // px
    raise ValueError(f"no (px 1 pz) grid of {np_} ranks divides {nx} x {nz} cells")


def grid(np_: int) -> tuple[int, int, int]:
    """Processor grid of the bench bed."""
    return processor_grid(np_, bed.BOX.nx, bed.BOX.nz)


@dataclass
class LegResult:
    name: str
    np: int
    sim_time: float
    wall_s: float
    dem_steps: int | None = None
    gas_steps: int | None = None
    extra: dict[str, object] = field(default_factory=dict)

    @property
    def s_per_s(self) -> float:
        return self.wall_s / self.sim_time


class _Usage:
    """CPU seconds of the finished child processes (mpirun waits for its ranks,
    so theirs are included) and the 1-min load average over a leg."""

    def __init__(self) -> None:
        self.cpu_s = self.wall_s = self.load_start = self.load_end = 0.0
        self._cpu0 = self._wall0 = 0.0

    def __enter__(self) -> _Usage:
        self._cpu0 = _children_cpu_s()
        self._wall0 = time.monotonic()
        self.load_start = os.getloadavg()[0]
        return self

    def __exit__(self, *exc: object) -> None:
        self.cpu_s = _children_cpu_s() - self._cpu0
        self.wall_s = time.monotonic() - self._wall0
        self.load_end = os.getloadavg()[0]

    def extra(self, np_: int) -> dict[str, object]:
        """cpu_utilisation = CPU s / (ranks x wall s): about 1 when each rank had a
        core throughout (waiting ranks spin, so they count as busy); well below 1
        means the leg was starved by other work and its wall time is inflated."""
        return {"cpu_s": self.cpu_s, "cpu_utilisation": self.cpu_s / (np_ * self.wall_s) if self.wall_s > 0 else None,
                "load_average_1min": [self.load_start, self.load_end]}


def _children_cpu_s() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _count_time_lines(log: Path) -> int:
    return sum(1 for line in log.read_text(errors="replace").splitlines() if re.match(r"^Time = ", line))


def coupled(work: Path, positions: np.ndarray, sim_time: float, np_: int) -> LegResult:
    """(a) cfdDemFoam on the bench run folder (the run.json commands); cost split
    from its timing.json."""
    folder = work / f"coupled_np{np_}"
    shutil.rmtree(folder, ignore_errors=True)
    write_run_folder(folder, bed.bench_case(positions, sim_time, grid(np_)), f"bench_np{np_}")
    return coupled_in(folder, sim_time, np_, f"coupled np{np_}")


def coupled_in(folder: Path, sim_time: float, np_: int, label: str) -> LegResult:
    """cfdDemFoam in a written run folder: its run.json prepare commands (mesh
    generation and decomposition, not timed, as for the gas-alone and DPMFoam legs:
    about 1 s of the 2-rank leg), then its solve command, timed."""
    solver_path()
    commands = read_run_manifest(folder).commands
    assert commands is not None
    for cmd in commands.prepare:
        _run_logged(cmd, folder, folder / f"log.{cmd[0]}", None, 600.0, cmd[0])
    (solve,) = commands.solve
    with _Usage() as usage:
        _run_logged(solve, folder, folder / "log.cfdDemFoam", sim_time, 7200, label)
    timing = json.loads((folder / "timing.json").read_text())
    return LegResult(
        "coupled", np_, sim_time, usage.wall_s, dem_steps=int(timing["n_dem_steps"]),
        gas_steps=int(timing["n_gas_steps"]),
        extra={"timing": timing, "mean_gas_dt": sim_time / max(1, int(timing["n_gas_steps"])), **usage.extra(np_)},
    )


def dem_steps(sim_time: float) -> int:
    """DEM steps in sim_time at the bench bed's step tau_coll / 32."""
    return int(round(sim_time / (bed.TAU_COLL / 32.0)))


def dem_alone_options(positions: np.ndarray, sim_time: float, np_: int) -> RunFolderOptions:
    """The bench run folder with in.dem_alone: LIGGGHTS alone for sim_time, a thermo line
    every 1000 steps."""
    case = bed.bench_case(positions, sim_time, grid(np_))
    options = run_folder_options(case, f"dem_np{np_}")
    script = DemAloneScript("dem_alone", ("thermo 1000", f"run {dem_steps(sim_time)}"))
    assert options.dem is not None
    return replace(options, dem=replace(options.dem, alone_scripts=(script,)))


def dem_alone(work: Path, positions: np.ndarray, sim_time: float, np_: int) -> LegResult:
    """(b) LIGGGHTS alone: the same in.liggghts, particles, contacts and DEM step, no gas."""
    folder = work / f"dem_alone_np{np_}"
    shutil.rmtree(folder, ignore_errors=True)
    build_run_folder(folder, dem_alone_options(positions, sim_time, np_))
    n_steps = dem_steps(sim_time)
    with _Usage() as usage:
        log = run_liggghts(folder / "in.dem_alone", folder, timeout_s=900, np=np_)
    loop = re.search(r"Loop time of (\S+) on", log)
    return LegResult("dem_alone", np_, sim_time, usage.wall_s, dem_steps=n_steps,
                     extra={"liggghts_loop_s": float(loop.group(1)) if loop else None, **usage.extra(np_)})


def _foam(cmd: list[str], cwd: Path, log: str, timeout: float = 900) -> None:
    proc = subprocess.run(cmd, cwd=cwd, env=foam_environment(), capture_output=True, text=True, timeout=timeout)
    (cwd / log).write_text(proc.stdout + proc.stderr)
    if proc.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed in {cwd}:\n{(proc.stdout + proc.stderr)[-2500:]}")


def gas_alone_options(sim_time: float, gas_steps: int, np_: int) -> RunFolderOptions:
    """The bench bed's mesh and gas for OpenFOAM's pimpleFoam: fixed step
    sim_time/gas_steps, kinematic p and nu, no particles (no DEM part, no run.json)."""
    case = bed.bench_case(np.zeros((0, 3)), sim_time, grid(np_))
    options = run_folder_options(case, f"gas_np{np_}")
    return replace(options, solver="pimpleFoam", dem=None, manifest=None,
                   time=replace(options.time, first_delta_t=sim_time / gas_steps, adjust_time_step=False),
                   gas=replace(options.gas, kinematic_units=True))


def gas_alone(work: Path, sim_time: float, gas_steps: int, np_: int) -> LegResult:
    """(c) the gas solve alone: OpenFOAM's pimpleFoam (Debian binary), same mesh,
    same PIMPLE settings and fixed step sim_time/gas_steps, empty column at U."""
    folder = work / f"gas_alone_np{np_}"
    shutil.rmtree(folder, ignore_errors=True)
    dt = sim_time / gas_steps
    build_run_folder(folder, gas_alone_options(sim_time, gas_steps, np_))
    _foam(["blockMesh"], folder, "log.blockMesh")
    if np_ > 1:
        _foam(["decomposePar", "-force"], folder, "log.decomposePar")
    cmd = ["pimpleFoam"] if np_ == 1 else ["mpirun", "-np", str(np_), "pimpleFoam", "-parallel"]
    with _Usage() as usage:
        _run_logged(cmd, folder, folder / "log.pimpleFoam", sim_time, 900, f"gas alone np{np_}")
    return LegResult("gas_alone", np_, sim_time, usage.wall_s, gas_steps=_count_time_lines(folder / "log.pimpleFoam"),
                     extra={"solver": "pimpleFoam", "deltaT": dt, **usage.extra(np_)})


def dpmfoam(work: Path, positions: np.ndarray, sim_time: float, np_: int) -> LegResult:
    """(d) OpenFOAM's DPMFoam (Debian /usr/bin/DPMFoam) on the same bed."""
    folder = work / f"dpmfoam_np{np_}"
    shutil.rmtree(folder, ignore_errors=True)
    info = write_dpmfoam_case(folder, positions, sim_time, grid(np_))
    _foam(["blockMesh"], folder, "log.blockMesh")
    if np_ > 1:
        _foam(["decomposePar", "-force"], folder, "log.decomposePar")
    cmd = ["DPMFoam"] if np_ == 1 else ["mpirun", "-np", str(np_), "DPMFoam", "-parallel"]
    with _Usage() as usage:
        _run_logged(cmd, folder, folder / "log.DPMFoam", sim_time, 900, f"DPMFoam np{np_}")
    log = (folder / "log.DPMFoam").read_text(errors="replace")
    counts = [int(m) for m in re.findall(r"Current number of parcels\s*=\s*(\d+)", log)]
    return LegResult("dpmfoam", np_, sim_time, usage.wall_s, gas_steps=_count_time_lines(folder / "log.DPMFoam"),
                     extra={**info, "parcels_last": counts[-1] if counts else None, **usage.extra(np_)})
