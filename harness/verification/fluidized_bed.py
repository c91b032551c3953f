"""Check 4: bubbling bed of Muller particles (1.2 mm, 1000 kg/m^3, U_mf ~ 0.3 m/s)
at U = 0.6 m/s. The time-averaged inlet pressure (patch area average), less the
gas hydrostatic head rho_g g L_y, equals (bed weight - buoyancy)/area by the
global momentum balance of model A (integrate eps grad p + particle forces)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from harness.verification import references as ref
from harness.verification.liggghts import ContactSpec, ParticleType
from harness.verification.result import CheckResult, compare, not_run
from harness.verification.runfolder import Box, VerificationCase, lattice_positions, write_run_folder
from harness.verification.solver import (
    SolverMissing, patch_average_block, read_function_object, run_case, time_window_mean,
)

NAME = "fluidized_bed_pressure_drop"
TOL = 0.03
END_TIME = 0.5
AVERAGE_FROM = 0.2


def build_case() -> VerificationCase:
    box = Box(0.012, 0.072, 0.006, 6, 36, 3)
    p = ParticleType(1.2e-3, 1000.0)
    pos = lattice_positions(box, p.diameter, 0.024, 1.4 * p.diameter)
    return VerificationCase(
        box=box, types=[p], contact=ContactSpec.from_collision_time(p, 1e-4, 0.95, 0.95),
        particle_type=np.ones(len(pos), dtype=int), positions=pos,
        inlet_table=[(0.0, 0.6), (10.0, 0.6)], end_time=END_TIME, max_delta_t=5e-4,
        function_objects=patch_average_block("inletPressure", "p", "inlet"),
    )


def check_fluidized_bed(workdir: Path) -> list[CheckResult]:
    case = build_case()
    p = case.types[0]
    area = case.box.lx * case.box.lz
    reference = ref.fluidized_bed_pressure_drop(len(case.positions) * p.mass, p.density, case.rho_gas, area)
    folder = write_run_folder(workdir / "fluidized_bed", case, "fluidized_bed")
    try:
        run_case(folder, label="fluidized_bed")
    except SolverMissing as err:
        return [not_run(NAME, reference, TOL, "Pa", str(err))]
    rows = read_function_object(folder, "inletPressure", "surfaceFieldValue.dat")
    dp = time_window_mean(rows, AVERAGE_FROM, END_TIME) - case.rho_gas * ref.GRAVITY * case.box.ly
    return [compare(NAME, dp, reference, TOL, "Pa",
                    detail=f"{len(case.positions)} particles, U 0.6 m/s, mean over [{AVERAGE_FROM}, {END_TIME}] s "
                    "of the inlet area-averaged p minus rho_g g L_y")]
