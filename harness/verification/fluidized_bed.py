"""Check 4: bubbling bed of Muller particles (1.2 mm, 1000 kg/m^3, U_mf ~ 0.3 m/s)
at U = 0.9 m/s (3 U_mf, Muller's higher velocity) in a 16 x 10 mm section.

Reference: (W - B)/A. Model A's global momentum balance over a window [t0, t1]
is A (p(0) - rho_g g L_y) = W - B + dP/dt - (support by walls and floor), with P
the particles' vertical momentum. A bed this narrow slugs (0.1 s means of the
fluid force swing between 0.80 and 1.06 x the weight), so the value is the mean
of p(0) - rho_g g L_y less (P(t1) - P(t0)) / (A (t1 - t0)), P from a whole-domain
particleVelocity monitor; the raw mean is reported alongside.

p(0), the distributor pressure, is extrapolated from the first two cell layers,
p(0) = 1.5 p_0 - 0.5 p_1 (layer means of probes at cell centres), not read from
the inlet face: before solver commit 81146d0 the face held the first cell's value
and missed the bed's half-cell drop (11 % low here).

Measured with the series face flux and the inlet U_b fix (coupling/README.md):
+0.62 % (73.92 vs 73.47 Pa), the fluid force on the particles less dP/dt 0.985 x
the weight (the rest carried by the floor: particles resting on the
distributor), 5 gas cells clamped at the eps floor over 2005 gas steps. Before:
the fluid force 0.96-0.98 x the weight and the pressure 2-3.5 % low (the
inlet's momentum matrix saw U_sup, not U_sup/eps, and the bed surface faces
passed flux with too little pressure drop). Window [0.4, 1.0] s.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from harness.verification import references as ref
from harness.verification.liggghts import ContactSpec, ParticleType
from harness.verification.result import CheckResult, compare, not_run
from harness.spec.particle_physics import count_for_solid_fraction, random_sequential_addition
from harness.verification.verification_case import Box, VerificationCase, write_run_folder
from harness.verification.solver import (
    SolverFailed, SolverMissing, patch_average_block, probes_block, read_monitor, read_function_object, run_case, time_window_mean,
)

NAME = "fluidized_bed_pressure_drop"
TOL = 0.015
END_TIME = 1.0
U_IN = 0.9
FRICTION_PW = 0.1  # 0 gives the same balance (0.965 vs 0.976 x weight): the deficit is the floor, not wall friction
AVERAGE_FROM = 0.4  # start-up: the loose packing falls, then fluidizes (0.1 s windows: 0.93, 0.94, 0.96, then 0.97-0.98)


def bottom_probe_points(box: Box) -> list[tuple[float, float, float]]:
    """Cell centres of the first two cell layers (layer 0 first)."""
    dx, dy, dz = box.lx / box.nx, box.ly / box.ny, box.lz / box.nz
    return [((i + 0.5) * dx, (j + 0.5) * dy, (k + 0.5) * dz)
            for j in (0, 1) for k in range(box.nz) for i in range(box.nx)]


def build_case() -> VerificationCase:
    box = Box(0.016, 0.072, 0.010, 8, 36, 5)
    p = ParticleType(1.2e-3, 1000.0)
    # Random loose packing, not a lattice: a perfect lattice falls into vertical
    # columns that stand on the floor and never fluidize (seen: a static bed at
    # 89 % of the weight).
    y_max = 0.03
    n = count_for_solid_fraction(0.25, box.lx * y_max * box.lz, p.diameter)
    pos, _ = random_sequential_addition((box.lx, y_max, box.lz), [n], [p.diameter], seed=11)
    return VerificationCase(
        box=box, types=[p], contact=ContactSpec.from_collision_time(p, 1e-4, 0.95, 0.95, friction_pp=0.1, friction_pw=FRICTION_PW),
        particle_type=np.ones(len(pos), dtype=int), positions=pos,
        inlet_table=[(0.0, U_IN), (10.0, U_IN)], end_time=END_TIME, max_delta_t=5e-4,
        function_objects=patch_average_block("inletPressure", "p", "inlet")
        + probes_block("bottomPressure", "p", bottom_probe_points(box)),
        conservation_log=True,  # the mean fluid force on the particles says where a deficit comes from
        monitors={"bed_momentum": {"type": "particleVelocity", "interval": 0.005,
                                   "boxes": [((0.0, 0.0, 0.0), (box.lx, box.ly, box.lz))]}},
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
    hydrostatic = case.rho_gas * ref.GRAVITY * case.box.ly
    dp_face = time_window_mean(rows, AVERAGE_FROM, END_TIME) - hydrostatic
    probes = read_function_object(folder, "bottomPressure", "p")
    n_layer = case.box.nx * case.box.nz
    layer = [np.mean([time_window_mean(probes, AVERAGE_FROM, END_TIME, 1 + c + j * n_layer) for c in range(n_layer)])
             for j in (0, 1)]
    dp_raw = 1.5 * layer[0] - 0.5 * layer[1] - hydrostatic
    mom = read_monitor(folder, "bed_momentum")
    total_mass = len(case.positions) * p.mass

    def momentum_at(t: float) -> float:
        row = mom.iloc[(mom["time"] - t).abs().argmin()]
        if abs(row["time"] - t) > 1e-3:
            raise SolverFailed(f"no bed_momentum sample near t = {t}")
        return float(row["n_0"]) * p.mass * float(row["uy_0"])

    window = END_TIME - AVERAGE_FROM
    rate = (momentum_at(END_TIME) - momentum_at(AVERAGE_FROM)) / window
    dp = dp_raw - rate / area
    cons = read_monitor(folder, "conservation")
    late = cons[cons["time"] > AVERAGE_FROM]
    weight = total_mass * ref.GRAVITY
    support = (float(late["fluid_force_y"].mean()) - rate) / weight
    sel = rows[:, 0] > AVERAGE_FROM
    fluctuation = float(np.std(rows[sel, 1]))
    return [compare(NAME, dp, reference, TOL, "Pa",
                    detail=f"{len(case.positions)} particles, U {U_IN} m/s, window [{AVERAGE_FROM}, {END_TIME}] s: "
                    f"mean p(0) - rho_g g L_y {dp_raw:.3f} Pa extrapolated from the first 2 cell layers (inlet face value "
                    f"{dp_face:.3f} Pa, std {fluctuation:.2f} Pa), particle momentum rate "
                    f"{rate / area:+.3f} Pa x A removed; fluid force on particles less dP/dt = {support:.4f} x weight")]
