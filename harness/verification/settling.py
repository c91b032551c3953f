"""Check 2: one particle settling in still air, cells of 5 d_p.

d = 0.1 mm, rho = 1000 kg/m^3 (Re ~ 2: the Wen-Yu branch with its Re^0.687 term,
a relaxation time of ~0.03 s, so 0.2 s of fall is > 6 relaxation times). The
reference solves drag = (rho_p - rho_g) V_p g, the pressure-gradient force of
hydrostatic gas being the buoyancy, at the volume fraction of the particle's cell
eps = 1 - V_p / V_cell (DESIGN.md section 4 drag, scipy brentq).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from harness.verification import references as ref
from harness.verification.liggghts import ContactSpec, ParticleType
from harness.verification.result import CheckResult, compare, not_run
from harness.verification.runfolder import Box, VerificationCase, write_run_folder
from harness.verification.solver import SolverMissing, read_monitor, run_case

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
                               "boxes": [((0.0, 0.0, 0.0), (box.lx, box.ly, box.lz))]}},
    )
    return case, eps_cell


def check_settling(workdir: Path) -> list[CheckResult]:
    case, eps_cell = build_case()
    w_ref = ref.terminal_velocity(eps_cell, DIAMETER, DENSITY, case.rho_gas, case.mu_gas)
    folder = write_run_folder(workdir / "settling", case, "settling")
    try:
        run_case(folder, label="settling")
    except SolverMissing as err:
        return [not_run(NAME, w_ref, TOL, "m/s", str(err))]
    mon = read_monitor(folder, "particle")
    late = mon[mon["time"] >= AVERAGE_FROM]
    w = float(-late["uy_0"].mean())
    drift = float(late["uy_0"].max() - late["uy_0"].min())
    re = ref.reynolds(eps_cell, case.rho_gas, w_ref, DIAMETER, case.mu_gas)
    return [compare(NAME, w, w_ref, TOL, "m/s",
                    detail=f"d {DIAMETER} m, rho_p {DENSITY}, cell 5 d_p, eps_cell {eps_cell:.5f}, "
                    f"Re {re:.2f}, mean -u_y over t >= {AVERAGE_FROM} s (spread {drift:.2e} m/s); "
                    f"Stokes value {ref.stokes_terminal_velocity(DIAMETER, DENSITY, case.rho_gas, case.mu_gas):.4f} m/s")]
