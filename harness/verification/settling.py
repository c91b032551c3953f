"""Check 2: one particle settling in still air, cells of 5 d_p.

The drag law fixes the SLIP velocity: with two-way coupling the particle drags
the gas of its own cell down with it (here ~ -0.03 m/s, 10 % of the fall speed,
the known self-induced velocity of unresolved CFD-DEM at small dx/d_p), so the
measured value is the particle velocity minus the gas velocity of the cell that
holds it (the solver interpolates with the deposition weights, all in that cell
for a particle 5 times smaller than the cell), at the final time.

d = 0.1 mm, rho = 1000 kg/m^3 (Re ~ 2: the Wen-Yu branch with its Re^0.687 term,
a relaxation time of ~0.03 s, so 0.2 s of fall is > 6 relaxation times). The
reference solves drag = (rho_p - rho_g) V_p g, the pressure-gradient force of
hydrostatic gas being the buoyancy, at the volume fraction of the particle's cell
eps = 1 - V_p / V_cell (coupling/README.md, "Equations as implemented", drag: Gidaspow 1994; scipy brentq).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from harness.verification import references as ref
from harness.verification.liggghts import ContactSpec, ParticleType
from harness.verification.result import CheckResult, compare, not_run
from harness.verification.verification_case import Box, VerificationCase, write_run_folder
from harness.verification.solver import (
    SolverFailed, SolverMissing, block_cell_index, read_internal_field, read_monitor, run_case,
)
from harness.toolchain_env import foam_environment  # noqa: F401  (environment for the run)

NAME = "settling_terminal_velocity"
TOL = 0.02
DIAMETER = 1e-4
DENSITY = 1000.0
CELLS_PER_DIAMETER = 5
END_TIME = 0.2
AVERAGE_FROM = 0.16


def build_case() -> tuple[VerificationCase, float]:
    dx = CELLS_PER_DIAMETER * DIAMETER
    box = Box(3 * dx, 120 * dx, 3 * dx, 3, 120, 3)
    p = ParticleType(DIAMETER, DENSITY)
    eps_cell = 1.0 - ref.sphere_volume(DIAMETER) / box.cell_volume
    case = VerificationCase(
        box=box, types=[p], contact=ContactSpec.from_collision_time(p, 1e-4, 0.95, 0.95),
        particle_type=np.array([1]), positions=np.array([[1.5 * dx, 110.5 * dx, 1.5 * dx]]),
        inlet_table=[(0.0, 0.0), (10.0, 0.0)], end_time=END_TIME, max_delta_t=2e-4,
        monitors={"particle": {"type": "particleVelocity", "interval": 0.002,
                               "boxes": [((0.0, 0.0, 0.0), (box.lx, box.ly, box.lz))]},
                  "height": {"type": "particleTypeHeight", "interval": 0.002}},
    )
    return case, eps_cell


def check_settling(workdir: Path) -> list[CheckResult]:
    case, eps_cell = build_case()
    w_ref_nominal = ref.terminal_velocity(eps_cell, DIAMETER, DENSITY, case.rho_gas, case.mu_gas)
    folder = write_run_folder(workdir / "settling", case, "settling")
    try:
        run_case(folder, label="settling")
    except SolverMissing as err:
        return [not_run(NAME, w_ref_nominal, TOL, "m/s", str(err))]
    velocity = read_monitor(folder, "particle")
    height = read_monitor(folder, "height")
    last_v, last_y = velocity.iloc[-1], height.iloc[-1]
    if abs(last_v["time"] - END_TIME) > 1e-9 or abs(last_y["time"] - END_TIME) > 1e-9:
        raise SolverFailed(f"monitors do not end at {END_TIME} s")
    b = case.box
    dx = b.ly / b.ny
    cell = block_cell_index(1, int(last_y["ymean_1"] // dx), 1, b.nx, b.ny)
    time_dir = folder / f"{END_TIME:g}"
    u_gas = float(read_internal_field(time_dir / "U")[cell, 1])
    eps_solver = float(read_internal_field(time_dir / "voidfraction")[cell])
    w_ref = ref.terminal_velocity(eps_solver, DIAMETER, DENSITY, case.rho_gas, case.mu_gas)
    slip = float(u_gas - last_v["uy_0"])
    late = velocity[velocity["time"] >= AVERAGE_FROM]["uy_0"]
    re = ref.reynolds(eps_solver, case.rho_gas, w_ref, DIAMETER, case.mu_gas)
    return [compare(NAME, slip, w_ref, TOL, "m/s",
                    detail=f"slip u_gas - u_p at t = {END_TIME} s: particle {-last_v['uy_0']:.5f} m/s down "
                    f"(steady: spread {late.max() - late.min():.1e} over t >= {AVERAGE_FROM} s), gas in its cell "
                    f"{u_gas:+.5f} m/s; d {DIAMETER} m, rho_p {DENSITY}, cell 5 d_p, eps of the cell {eps_solver:.5f} "
                    f"(1 - V_p/V_cell = {eps_cell:.5f}), Re {re:.2f}; Stokes value "
                    f"{ref.stokes_terminal_velocity(DIAMETER, DENSITY, case.rho_gas, case.mu_gas):.4f} m/s")]
