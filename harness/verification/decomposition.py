"""Check 7: the same short Muller-like run on 1 and 2 MPI ranks (simple 2 1 1,
LIGGGHTS on the same grid): particle count and bed mass equal, mean bed height
after 0.05 s equal to 1e-6 relative (the runs are compared sample by sample, so
this tests bitwise-close trajectories, not only statistics)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from harness.verification.liggghts import ContactSpec, ParticleType
from harness.verification.result import CheckResult, compare, not_run
from harness.verification.runfolder import Box, VerificationCase, lattice_positions, write_run_folder
from harness.verification.solver import SolverMissing, read_monitor, run_case

TOL = 1e-6
END_TIME = 0.05


def build_case() -> VerificationCase:
    dx = 1.375e-3
    box = Box(16 * dx, 48 * dx, 8 * dx, 16, 48, 8)
    p = ParticleType(1.2e-3, 1000.0)
    pos = lattice_positions(box, p.diameter, 16 * dx, 1.3 * p.diameter)
    return VerificationCase(
        box=box, types=[p], contact=ContactSpec.from_collision_time(p, 1e-4, 0.95, 0.95),
        particle_type=np.ones(len(pos), dtype=int), positions=pos,
        inlet_table=[(0.0, 0.6), (10.0, 0.6)], end_time=END_TIME, max_delta_t=2.5e-4,
        monitors={"typeHeights": {"type": "particleTypeHeight", "interval": 0.01}},
    )


def check_decomposition(workdir: Path) -> list[CheckResult]:
    base = build_case()
    mass = base.types[0].mass
    names = ("decomposition_particle_count", "decomposition_bed_mass", "decomposition_mean_height")
    try:
        finals = []
        for n, grid in ((1, (1, 1, 1)), (2, (2, 1, 1))):
            folder = write_run_folder(workdir / f"decomposition_np{n}", replace(base, decomposition=grid), f"np{n}")
            run_case(folder, label=f"decomposition np{n}")
            mon = read_monitor(folder, "typeHeights")
            finals.append(mon.iloc[(mon["time"] - END_TIME).abs().argmin()])
    except SolverMissing as err:
        return [not_run(nm, float("nan"), TOL, u, str(err)) for nm, u in zip(names, ("-", "kg", "m"))]
    one, two = finals
    return [
        compare(names[0], float(two["n_1"]), float(one["n_1"]), 0.0, "-",
                detail=f"np2 vs np1 at t = {one['time']:g} s (initial {len(base.positions)})"),
        compare(names[1], float(two["n_1"]) * mass, float(one["n_1"]) * mass, TOL, "kg",
                detail="count x particle mass (one particle type)"),
        compare(names[2], float(two["ymean_1"]), float(one["ymean_1"]), TOL, "m",
                detail=f"mean particle height, np2 vs np1 at t = {one['time']:g} s (exact trajectories, not statistics)"),
    ]
