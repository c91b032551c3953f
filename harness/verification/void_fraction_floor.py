"""Check: the gas void-fraction floor (cfdDem::gasVoidFraction, eps_gas = max(eps, 0.36)).

A frozen 1 x 10 x 1 column of 2 mm cells with slip walls and a steady superficial
inflow U_sup. One cell holds 14 overlapping 1 mm beads (a frozen bed lets them
overlap): deposited eps ~ 0.08, far below the floor 0.36 (random close packing,
coupling/src/cfdDemCoupling/gasPhase/gasVoidFraction.H). Another holds one bead
(eps ~ 0.93, above the floor). In steady plug flow, continuity of the gas,
div(eps_gas U) = 0, gives the interstitial velocity of every cell as
U_sup / eps_gas: U_sup / 0.36 in the dense cell (U_sup / 0.08, 4.5 times more, if the
gas equations took the deposited eps), U_sup / eps in the other. The reference takes
eps from the solver's deposited field (the floor is the only thing between the two)
and U_sup from the inlet; the floor value is the documented design constant.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from harness.verification.liggghts import ContactSpec, ParticleType
from harness.verification.result import CheckResult, compare, not_run
from harness.verification.solver import SolverMissing, block_cell_index, read_internal_field, run_case
from harness.verification.verification_case import Box, VerificationCase, write_run_folder

FLOOR = "void_fraction_floor_dense_cell"
ABOVE = "void_fraction_floor_open_cell"
EPS_FLOOR = 0.36
TOL = 0.02
CELL = 2.0e-3
GLASS = ParticleType(1.0e-3, 2500.0)
U_SUP = 0.05  # m/s
DENSE_CELL, OPEN_CELL = 3, 7  # cell rows (y) of the column
END_TIME = 0.02


def build_case() -> VerificationCase:
    r = 0.5 * GLASS.diameter
    rng = np.random.default_rng(21)
    # 14 centres inside the dense cell, each sphere wholly inside it (the divided
    # deposition then puts all of its volume there)
    lo = np.array([r, DENSE_CELL * CELL + r, r])
    dense = lo + rng.uniform(0.0, CELL - 2 * r, size=(14, 3))
    single = np.array([[0.5 * CELL, (OPEN_CELL + 0.5) * CELL, 0.5 * CELL]])
    pos = np.vstack([dense, single])
    return VerificationCase(
        box=Box(CELL, 10 * CELL, CELL, 1, 10, 1), types=[GLASS],
        contact=ContactSpec.from_collision_time(GLASS, 1e-4, 0.9, 0.9),
        particle_type=np.ones(len(pos), dtype=int), positions=pos,
        inlet_table=[(0.0, U_SUP), (10.0, U_SUP)], end_time=END_TIME, max_delta_t=5e-4,
        frozen=True, gas_slip_walls=True,
    )


def check_void_fraction_floor(workdir: Path) -> list[CheckResult]:
    case = build_case()
    folder = write_run_folder(workdir / "void_fraction_floor", case, "void_fraction_floor")
    try:
        run_case(folder, label="void-fraction floor")
    except SolverMissing as err:
        return [not_run(FLOOR, U_SUP / EPS_FLOOR, TOL, "m/s", str(err)),
                not_run(ABOVE, U_SUP, TOL, "m/s", str(err))]
    time_dir = folder / f"{END_TIME:g}"
    u = read_internal_field(time_dir / "U")
    eps = read_internal_field(time_dir / "voidfraction")
    b = case.box
    results = []
    for name, row in ((FLOOR, DENSE_CELL), (ABOVE, OPEN_CELL)):
        cell = block_cell_index(0, row, 0, b.nx, b.ny)
        eps_dep = float(eps[cell])
        eps_gas = max(eps_dep, EPS_FLOOR)
        expected = U_SUP / eps_gas
        result = compare(name, float(u[cell, 1]), expected, TOL, "m/s",
                         detail=f"interstitial U_y of cell row {row} vs continuity U_sup / eps_gas = {U_SUP:g} / "
                                f"max({eps_dep:.4f}, {EPS_FLOOR}) (unfloored: {U_SUP / eps_dep:.4g} m/s)")
        if name == FLOOR and not eps_dep < EPS_FLOOR - 0.1:
            result = result.model_copy(update={"passed": False,
                                               "detail": f"the dense cell's eps {eps_dep:.3f} is not below the floor; "
                                                         + result.detail})
        results.append(result)
    return results
