"""Check 4: bubbling bed of Muller particles (1.2 mm, 1000 kg/m^3, U_mf ~ 0.3 m/s)
at U = 0.9 m/s (3 U_mf, Muller's higher velocity) in a 16 x 10 mm section.

A bed this narrow slugs: 50 ms means of the fluid force on the particles swing
between 0.78 and 1.19 x their weight, so a 0.4 s mean of the raw pressure drop is
only known to ~+-10 %, and seconds of averaging would be needed for 3 %. The
check therefore uses the exact finite-window balance of model A,
A (p_in - rho_g g L_y) = W - B + dP/dt (+ wall support), with the particle
momentum P = M mean(v_y) from a whole-domain particleVelocity monitor at the
window ends: value = mean(p_in - rho_g g L_y) - (P(t1) - P(t0)) / (A (t1 - t0)).
The raw mean is reported alongside.

Where the distributor pressure is read: fixedFluxPressure at the inlet has a
zero flux-driven normal gradient (only rho_g g), so the inlet FACE value equals
the first cell's pressure and misses the half cell of bed below that cell centre
(~8.6 Pa of 73 here). The check extrapolates linearly from the first two cell
layers instead: p(0) = 1.5 p_0 - 0.5 p_1 (layer means of probes at cell centres). The time-averaged inlet pressure (patch area average), less the
gas hydrostatic head rho_g g L_y, equals (bed weight - buoyancy)/area by the
global momentum balance of model A (integrate eps grad p + particle forces)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from harness.verification import references as ref
from harness.verification.liggghts import ContactSpec, ParticleType
from harness.verification.result import CheckResult, compare, not_run
from harness.verification.runfolder import Box, VerificationCase, random_packing, write_run_folder
from harness.verification.solver import (
    SolverFailed, SolverMissing, patch_average_block, probes_block, read_monitor, read_function_object, run_case, time_window_mean,
)

NAME = "fluidized_bed_pressure_drop"
TOL = 0.03
END_TIME = 0.6
U_IN = 0.9
FRICTION_PW = 0.1  # tried 0: no change in the balance (0.905 vs 0.922 x weight, within noise)
AVERAGE_FROM = 0.2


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
    pos = random_packing(box, p.diameter, 0.03, 0.25, seed=11)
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
