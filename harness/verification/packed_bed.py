"""Check 3: frozen uniform bed (no `fix integrate`), 3 superficial velocities.

d = 1 mm spheres, 8 per 2.5 mm cell at the cell's quarter points, in the bottom 10
cell layers: every satellite of the deposition lies in its particle's cell, so
every bed cell has the same eps = 1 - 8 (pi/6) (d/dx)^3 = 0.732 (< 0.8: Ergun,
selected exactly with GidaspowSharp). The inlet steps through three velocities;
at the end of each plateau the pressure gradient between two probe planes inside
the bed, less the gas hydrostatic rho_g g (p in the run folder includes it), is
compared with Ergun at the voidage the solver measures between the planes
(gasVolumeFraction monitor). Gas walls are slip so that only the drag law is
tested, not wall shear.

Why not a random packing: at 2.5 d_p cells a random bed (solid fraction 0.30) has
cell eps from 0.61 to 0.77 (std 0.033), and the Ergun drop of such a bed lies
between the bounds of its cell field, -3.1 to +1.2 % (U 0.1 m/s) and -1.5 to
+1.5 % (0.6 m/s) of Ergun at the mean eps (layers of parallel cells, parallel
columns; measured on the solver's field): it cannot check 0.5 %. Measured
there: -0.49, -0.58, -0.76 % (before the series face flux and the inlet fix of
coupling/README.md: -0.83, -0.93, -1.12 %).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from harness.spec.particle_physics import cell_lattice
from harness.verification import references as ref
from harness.verification.liggghts import ContactSpec, ParticleType
from harness.verification.result import CheckResult, compare, not_run
from harness.verification.verification_case import Box, VerificationCase, write_run_folder
from harness.verification.solver import (
    SolverMissing, probes_block, solver_path, read_function_object, read_monitor, run_case, time_window_mean,
)

TOL = 0.005
DIAMETER = 1e-3
DENSITY = 2500.0
VELOCITIES = (0.1, 0.3, 0.6)
PLATEAU = 0.04  # s per velocity
Y_LOW, Y_HIGH = 0.00625, 0.01875  # probe planes (cell centres), bed top at 0.025


BED_LAYERS = 10  # bed top at 0.025 m


def build_case() -> VerificationCase:
    box = Box(0.01, 0.04, 0.01, 4, 16, 4)
    p = ParticleType(DIAMETER, DENSITY)
    pos = cell_lattice((box.lx / box.nx, box.ly / box.ny, box.lz / box.nz), (box.nx, BED_LAYERS, box.nz))
    table: list[tuple[float, float]] = []
    for i, u in enumerate(VELOCITIES):
        table += [(i * PLATEAU + (0.005 if i else 0.0), u), ((i + 1) * PLATEAU, u)]
    xz = [0.00375, 0.00625]
    points = [(x, y, z) for y in (Y_LOW, Y_HIGH) for x in xz for z in xz]
    return VerificationCase(
        box=box, types=[p], contact=ContactSpec.from_collision_time(p, 1e-4, 0.97, 0.97),
        particle_type=np.ones(len(pos), dtype=int), positions=pos, inlet_table=table,
        end_time=len(VELOCITIES) * PLATEAU, frozen=True, gas_slip_walls=True, max_delta_t=2.5e-4,
        monitors={"bed_voidage": {"type": "gasVolumeFraction", "interval": 0.005,
                                  "boxes": [((0.0, Y_LOW, 0.0), (box.lx, Y_HIGH, box.lz))]}},
        function_objects=probes_block("pressureProbes", "p", points),
        drag_model="GidaspowSharp",  # Ergun exactly below eps = 0.8 (the blend: 0.18-0.37 % less here)
    )


def check_packed_bed(workdir: Path) -> list[CheckResult]:
    names = [f"packed_bed_ergun_U{u:g}" for u in VELOCITIES]
    try:
        solver_path()
        case = build_case()
        folder = write_run_folder(workdir / "packed_bed", case, "packed_bed")
        run_case(folder, label="packed_bed")
    except SolverMissing as err:
        return [not_run(n, float("nan"), TOL, "Pa/m", str(err)) for n in names]
    eps = float(read_monitor(folder, "bed_voidage")["eps_0"].mean())
    probes = read_function_object(folder, "pressureProbes", "p")
    results = []
    for i, (u, name) in enumerate(zip(VELOCITIES, names)):
        t1 = (i + 1) * PLATEAU
        t0 = t1 - 0.3 * PLATEAU
        low = np.mean([time_window_mean(probes, t0, t1, c) for c in range(1, 5)])
        high = np.mean([time_window_mean(probes, t0, t1, c) for c in range(5, 9)])
        gradient = (low - high) / (Y_HIGH - Y_LOW) - case.rho_gas * ref.GRAVITY
        ergun = ref.ergun_pressure_gradient(u, eps, DIAMETER, case.rho_gas, case.mu_gas)
        results.append(compare(name, gradient, ergun, TOL, "Pa/m",
                               detail=f"U {u} m/s, measured eps {eps:.4f} (solver cells between probe planes), "
                               f"mean over t in [{t0:.3g}, {t1:.3g}] s, hydrostatic rho_g g removed"))
    return results
