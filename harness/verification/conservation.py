"""Checks 5 and 6 read from monitors/conservation.csv (conservationLog yes) of a
short Muller-like run at dx/d_p = 1.15 with particles touching the walls:
5. |solid_volume_in_cells - particle_volume| / particle_volume, max over steps;
6. |fluid_force + gas_source| / |fluid_force| (vector norms), max over steps.
The solver's own tests own these checks; `harness verify` runs the same kind of
case so that the JSON lists all seven."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from harness.verification.liggghts import ContactSpec, ParticleType
from harness.verification.result import CheckResult, compare, not_run
from harness.verification.runfolder import Box, VerificationCase, lattice_positions, write_run_folder
from harness.verification.solver import SolverMissing, read_monitor, run_case

VOLUME = "conservation_volume"
MOMENTUM = "conservation_momentum"
VOLUME_TOL = 1e-9
MOMENTUM_TOL = 1e-8


def build_case() -> VerificationCase:
    dx = 1.375e-3  # Muller: 44 mm / 32 cells, dx/d_p = 1.15
    box = Box(16 * dx, 32 * dx, 8 * dx, 16, 32, 8)
    p = ParticleType(1.2e-3, 1000.0)
    pos = lattice_positions(box, p.diameter, 12 * dx, 1.25 * p.diameter, wall_touching=True)
    return VerificationCase(
        box=box, types=[p], contact=ContactSpec.from_collision_time(p, 1e-4, 0.95, 0.95),
        particle_type=np.ones(len(pos), dtype=int), positions=pos,
        inlet_table=[(0.0, 0.6), (10.0, 0.6)], end_time=0.01, max_delta_t=2.5e-4, conservation_log=True,
    )


def check_conservation(workdir: Path) -> list[CheckResult]:
    case = build_case()
    folder = write_run_folder(workdir / "conservation", case, "conservation")
    try:
        run_case(folder, label="conservation")
    except SolverMissing as err:
        return [not_run(VOLUME, 0.0, VOLUME_TOL, "-", str(err), "absolute"),
                not_run(MOMENTUM, 0.0, MOMENTUM_TOL, "-", str(err), "absolute")]
    c = read_monitor(folder, "conservation")
    vol_err = np.abs(c["solid_volume_in_cells"] - c["particle_volume"]) / c["particle_volume"]
    force = c[["fluid_force_x", "fluid_force_y", "fluid_force_z"]].to_numpy()
    source = c[["gas_source_x", "gas_source_y", "gas_source_z"]].to_numpy()
    mom_err = np.linalg.norm(force + source, axis=1) / np.linalg.norm(force, axis=1)
    n = len(c)
    return [
        compare(VOLUME, float(vol_err.max()), 0.0, VOLUME_TOL, "-", tolerance_kind="absolute",
                detail=f"max over {n} coupling steps, {len(case.positions)} particles, dx/d_p 1.15, wall-touching"),
        compare(MOMENTUM, float(mom_err.max()), 0.0, MOMENTUM_TOL, "-", tolerance_kind="absolute",
                detail=f"max over {n} coupling steps of |F_fluid + S_gas| / |F_fluid|"),
    ]
