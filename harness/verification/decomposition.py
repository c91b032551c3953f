"""Check 7: the same short Muller-like run on 1 and 2 MPI ranks (simple 2 1 1,
LIGGGHTS on the same grid).

The particle count must be equal (one particle type, so the count is also the bed
mass: it is not compared twice). The two runs differ only by round-off
(summation order of ghost forces and of parallel reductions; the linear solvers
run to 1e-13 so that their tolerance is not the seed). Measured: the mean height
agrees to ~1e-14 at 0.02 s and ~1e-12 at 0.03 s, then the collapsing lattice
amplifies round-off chaotically (~1e-7 at 0.04 s, ~1e-5 at 0.05 s). So the
trajectory check is made at 0.03 s to 1e-6, and at 0.05 s the runs must give
the same statistic (mean bed height) to 1e-3 relative.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from harness.verification.liggghts import ContactSpec, ParticleType
from harness.verification.result import CheckResult, compare, not_run
from harness.spec.particle_physics import box_lattice
from harness.verification.verification_case import Box, VerificationCase, write_run_folder
from harness.verification.solver import SolverFailed, SolverMissing, read_monitor, run_case

TOL = 1e-6
STATISTIC_TOL = 1e-3
EXACT_TIME = 0.03
END_TIME = 0.05


def build_case() -> VerificationCase:
    dx = 1.375e-3
    box = Box(16 * dx, 48 * dx, 8 * dx, 16, 48, 8)
    p = ParticleType(1.2e-3, 1000.0)
    pos = box_lattice(box.lx, box.lz, p.diameter, 16 * dx, 1.3 * p.diameter)
    return VerificationCase(
        box=box, types=[p], contact=ContactSpec.from_collision_time(p, 1e-4, 0.95, 0.95),
        particle_type=np.ones(len(pos), dtype=int), positions=pos,
        inlet_table=[(0.0, 0.6), (10.0, 0.6)], end_time=END_TIME, max_delta_t=2.5e-4,
        monitors={"typeHeights": {"type": "particleTypeHeight", "interval": 0.01}},
        solver_tolerance=1e-13, p_rel_tol=0.0,
    )


def _row_at(mon, t: float):
    row = mon.iloc[(mon["time"] - t).abs().argmin()]
    if abs(row["time"] - t) > 1e-3:
        raise SolverFailed(f"no typeHeights sample near t = {t}")
    return row


def check_decomposition(workdir: Path) -> list[CheckResult]:
    base = build_case()
    names = ("decomposition_particle_count",
             f"decomposition_mean_height_t{EXACT_TIME:g}", f"decomposition_mean_height_t{END_TIME:g}")
    try:
        monitors = []
        for n, grid in ((1, (1, 1, 1)), (2, (2, 1, 1))):
            folder = write_run_folder(workdir / f"decomposition_np{n}", replace(base, decomposition=grid), f"np{n}")
            run_case(folder, label=f"decomposition np{n}")
            monitors.append(read_monitor(folder, "typeHeights"))
    except SolverMissing as err:
        return [not_run(nm, float("nan"), TOL, u, str(err)) for nm, u in zip(names, ("-", "m", "m"))]
    one, two = monitors
    e1, e2 = _row_at(one, END_TIME), _row_at(two, END_TIME)
    x1, x2 = _row_at(one, EXACT_TIME), _row_at(two, EXACT_TIME)
    return [
        compare(names[0], float(e2["n_1"]), float(e1["n_1"]), 0.0, "-",
                detail=f"np2 vs np1 at t = {e1['time']:g} s (initial {len(base.positions)})"),
        compare(names[1], float(x2["ymean_1"]), float(x1["ymean_1"]), TOL, "m",
                detail=f"mean particle height np2 vs np1 at t = {x1['time']:g} s: same trajectories "
                f"(relative difference {abs(x2['ymean_1'] / x1['ymean_1'] - 1):.1e})"),
        compare(names[2], float(e2["ymean_1"]), float(e1["ymean_1"]), STATISTIC_TOL, "m",
                detail=f"at t = {e1['time']:g} s round-off has grown chaotically (relative difference "
                f"{abs(e2['ymean_1'] / e1['ymean_1'] - 1):.1e}): same statistic to {STATISTIC_TOL:g}, not the same trajectory"),
    ]
