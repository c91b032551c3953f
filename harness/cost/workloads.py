"""The measurement of `harness calibrate`: short coupled runs of real case run folders
on this machine, their timing.json split, and their contact pairs counted by LIGGGHTS.

Each workload is one smoke-tier run of a case (every case by default, so both
solvers, lattice and random beds and a jet are in the fit), shortened to
`sim_time` simulated seconds and run on one rank with the run folder's own
commands (run.json). The particle-particle contact pairs are counted by Debian's
LIGGGHTS (`compute contact/atom`, summed, halved: each pair touches two
particles) on the initial particles.data and on the final restart the coupled
solver writes; their mean is the run's contact-pair count. LIGGGHTS counts in a
scratch folder (counting_folder), so a run folder is not changed after its run.
"""

from __future__ import annotations

import json
import re
import resource
import shutil
import subprocess
import tempfile
import time
from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

from contracts.run_manifest import read_run_manifest
from harness.cost.model import MeasuredWorkload
from harness.run_folder.generate import initial_bed, tier_runs, write_run_folder
from harness.spec.derived import (MAX_COURANT, MIN_CFD_STEPS, ResolvedRun, first_delta_t, jet_speed, velocity_reached,
                                  with_cost)
from harness.toolchain_env import foam_environment
from harness.verification.liggghts import run_liggghts
from harness.verification.solver import _run_logged

# One smoke run per case: (case, run id).
DEFAULT_WORKLOADS: tuple[tuple[str, str], ...] = (
    ("muller", "U0.9"), ("link", "B2"), ("goldschmidt", "X1_0.75_seed1"),
    ("patil", "M125_U1.20"), ("li_janssen", "Y0.4"),
)
COUNT_SCRIPT = "in.count_contacts"


def children_cpu_s() -> float:
    """CPU seconds of the finished child processes (mpirun waits for its ranks)."""
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def shortened(r: ResolvedRun, sim_time: float) -> ResolvedRun:
    """The run with end time sim_time (maxDeltaT recomputed as derived.resolve_run does)."""
    max_dt = min(r.tier_spec.max_delta_t or r.max_delta_t, sim_time / MIN_CFD_STEPS)
    return with_cost(replace(r, end_time=sim_time, max_delta_t=max_dt))


def counting_folder(run_dir: Path, scratch: Path) -> Path:
    """A scratch folder where LIGGGHTS reads a run's inputs and restarts (links) and
    writes its own script and log, so the run folder is not changed."""
    scratch.mkdir(parents=True)
    for name in ("in.liggghts", "particles.data", "dem"):
        (scratch / name).symlink_to((run_dir / name).resolve())
    return scratch


def count_contact_pairs(folder: Path, restart: Path | None) -> float:
    """Particle-particle pairs in contact in particles.data (restart None) or in a
    LIGGGHTS restart file, by Debian's liggghts on the folder's own in.liggghts."""
    head = "variable px index 1\nvariable py index 1\nvariable pz index 1\n"
    if restart is None:
        head += "variable restart index none\nvariable restarted index 0\n"
    else:
        head += f"variable restart index {restart.relative_to(folder)}\nvariable restarted index 1\n"
    (folder / COUNT_SCRIPT).write_text(
        head + (folder / "in.liggghts").read_text()
        + "compute cpa all contact/atom\ncompute npairs all reduce sum c_cpa\n"
        "thermo_style custom step atoms c_npairs\nrun 0\n")
    log = run_liggghts(folder / COUNT_SCRIPT, folder, timeout_s=300)
    m = re.search(r"^\s*Step\s+Atoms\s+\S+\s*\n\s*\d+\s+\d+\s+(\S+)", log, re.MULTILINE)
    if not m:
        raise RuntimeError(f"no contact count in the LIGGGHTS log of {folder / COUNT_SCRIPT}:\n{log[-1500:]}")
    return float(m.group(1)) / 2.0


def start_companions(folder: Path, n: int) -> list[subprocess.Popen[bytes]]:
    """n copies of a freshly written run folder, prepared, their solvers started: the
    other cores busy while the workload is timed, as a campaign keeps them (two runs
    side by side on two cores share the caches and the memory bandwidth)."""
    manifest = read_run_manifest(folder)
    assert manifest.commands is not None and manifest.solver is not None
    procs = []
    for k in range(n):
        copy = folder.parent / f"{folder.name}.companion{k}"
        shutil.rmtree(copy, ignore_errors=True)
        shutil.copytree(folder, copy)
        for cmd in manifest.commands.prepare:
            _run_logged(cmd, copy, copy / f"log.{cmd[0]}", None, 300.0, cmd[0])
        (solve,) = manifest.commands.solve
        with (copy / f"log.{manifest.solver}").open("wb") as out:
            procs.append(subprocess.Popen(solve, cwd=copy, env=foam_environment(), stdout=out,
                                          stderr=subprocess.STDOUT))
    return procs


def measure_workload(work: Path, spec_file: Path, r: ResolvedRun, log: Callable[[str], None],
                     companions: int = 0) -> MeasuredWorkload:
    name = f"{r.case}/{r.run_id}"
    folder = work / r.case / r.run_id
    shutil.rmtree(folder, ignore_errors=True)
    write_run_folder(folder, r, spec_file, 1, initial_bed(r))
    manifest = read_run_manifest(folder)
    commands, solver = manifest.commands, manifest.solver
    assert commands is not None and solver is not None  # harness generate writes both
    others = start_companions(folder, companions)
    # Timed as `harness run` times a run (harness-run.json wall_time_s): prepare and solve;
    # and the CPU seconds the processes got (on a shared machine wall time is mostly load).
    # The companions are not reaped before the measurement, so their CPU is not counted.
    start, cpu0 = time.monotonic(), children_cpu_s()
    try:
        for cmd in commands.prepare:
            _run_logged(cmd, folder, folder / f"log.{cmd[0]}", None, 300.0, cmd[0])
        (solve,) = commands.solve
        _run_logged(solve, folder, folder / f"log.{solver}", r.end_time, 1800.0, name)
        wall, cpu = time.monotonic() - start, children_cpu_s() - cpu0
    finally:
        for proc in others:
            if proc.wait(timeout=1800) != 0:
                log(f"[calibrate] {name}: a companion run exited {proc.returncode} (its log is beside the workload)")
    timing = json.loads((folder / "timing.json").read_text())
    restarts = sorted((folder / "dem").rglob("*.restart"), key=lambda p: p.stat().st_mtime)
    if not restarts:
        raise RuntimeError(f"{folder}: the coupled solver wrote no LIGGGHTS restart to count contacts in")
    with tempfile.TemporaryDirectory(prefix="contacts-") as tmp:
        scratch = counting_folder(folder, Path(tmp) / "count")
        pairs = 0.5 * (count_contact_pairs(scratch, None)
                       + count_contact_pairs(scratch, scratch / restarts[-1].relative_to(folder)))
    log(f"[calibrate] {name}: {wall:.1f} s wall, {cpu:.1f} s CPU beside {companions} companion run(s), "
        f"{timing['n_gas_steps']} gas / {timing['n_dem_steps']} DEM steps, "
        f"{pairs:.0f} contact pairs (mean of start and end)")
    return MeasuredWorkload(
        name=name, solver=solver, np=int(timing["np"]), n_particles=r.n_particles, n_cells=r.n_cells,
        n_dem_steps=int(timing["n_dem_steps"]), n_gas_steps=int(timing["n_gas_steps"]), contact_pairs=pairs,
        dem_s=float(timing["dem_s"]), gas_s=float(timing["gas_s"]), coupling_s=float(timing["coupling_s"]),
        io_s=float(timing["io_s"]), wall_s=wall, cpu_s=cpu, end_time=r.end_time, first_delta_t=first_delta_t(r),
        max_delta_t=r.max_delta_t, min_cell_size=r.min_cell_size,
        inlet_velocity=velocity_reached(r.inlet_schedule, r.end_time),
        jet_velocity=jet_speed(r),
        max_courant=MAX_COURANT,
    )


def measure(work: Path, sim_time: float, workloads: tuple[tuple[str, str], ...] = DEFAULT_WORKLOADS,
            log: Callable[[str], None] = print, companions: int = 0) -> list[MeasuredWorkload]:
    runs = {(r.case, r.run_id): (path, r) for path, r in tier_runs("smoke")}
    out = []
    for key in workloads:
        if key not in runs:
            raise ValueError(f"no smoke run {key[0]}/{key[1]}; one of {', '.join('/'.join(k) for k in runs)}")
        path, r = runs[key]
        out.append(measure_workload(work, path, shortened(r, sim_time), log, companions))
    return out
