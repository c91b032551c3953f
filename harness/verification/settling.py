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

from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd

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


def _fall_at_the_end(folder: Path, case: VerificationCase) -> tuple[pd.DataFrame, float, float]:
    """The particle monitor, and the gas's vertical velocity and void fraction in the
    bead's cell at END_TIME (the cell its monitored height is in)."""
    velocity = read_monitor(folder, "particle")
    height = read_monitor(folder, "height")
    last_v, last_y = velocity.iloc[-1], height.iloc[-1]
    if abs(last_v["time"] - END_TIME) > 1e-9 or abs(last_y["time"] - END_TIME) > 1e-9:
        raise SolverFailed(f"monitors do not end at {END_TIME} s")
    b = case.box
    cell = block_cell_index(1, int(last_y["ymean_1"] // (b.ly / b.ny)), 1, b.nx, b.ny)
    time_dir = folder / f"{END_TIME:g}"
    return (velocity, float(read_internal_field(time_dir / "U")[cell, 1]),
            float(read_internal_field(time_dir / "voidfraction")[cell]))


def check_settling(workdir: Path) -> list[CheckResult]:
    case, eps_cell = build_case()
    w_ref_nominal = ref.terminal_velocity(eps_cell, DIAMETER, DENSITY, case.rho_gas, case.mu_gas)
    folder = write_run_folder(workdir / "settling", case, "settling")
    try:
        run_case(folder, label="settling")
    except SolverMissing as err:
        return [not_run(NAME, w_ref_nominal, TOL, "m/s", str(err))]
    velocity, u_gas, eps_solver = _fall_at_the_end(folder, case)
    last_v = velocity.iloc[-1]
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


# --- the same fall in the ideal-gas solver (cfdDemRhoFoam): drag with the local density ---

IDEAL_GAS = "settling_ideal_gas_terminal_velocity"
MOVING_HEAT = "settling_particle_heating"
HOT_GAS_TEMPERATURE = 900.0  # K: rho = p M / (R T) = 0.38 kg/m3, a third of the written 1.2
WRITTEN_REFERENCE_DENSITY = 1.2  # kg/m3, transportProperties' rhoGas (the constant-density value)
COLD_PARTICLE_TEMPERATURE = 600.0  # K
# c_p raised (as the adsorption check's) so that the bead's thermal time m c_p / (h A)
# is ~0.1 s, longer than the 0.03 s it takes to reach its terminal slip
HEATING_CP = 5000.0  # J/kg/K
HEAT_TOL = 0.03


def build_ideal_gas_case() -> tuple[VerificationCase, float, float]:
    """The settling bed in cfdDemRhoFoam with nitrogen at 900 K (energy not solved, so
    T stays uniform) while transportProperties' reference rhoGas says 1.2 kg/m3: the
    drag must take the gas density at the particle from the thermo (ideal gas law),
    not the reference. The bead starts at 600 K and heats up while it falls: Gunn's h
    with the Reynolds number of its slip (a moving particle; the lumped-cooling check
    holds its beads still). Returns (case, eps of the cell, ideal-gas density)."""
    from harness.verification import thermal

    case, eps_cell = build_case()
    setup = ideal_gas_setup()
    # rho = p M / (R T), evaluated here from the setup (the solver's thermo is the code under test)
    rho_ideal = setup.pressure * setup.molar_mass / (thermal.R_GAS * setup.t_gas)
    hot = thermal.thermal_case(case, setup)
    return replace(hot, rho_gas=WRITTEN_REFERENCE_DENSITY), eps_cell, rho_ideal


def ideal_gas_setup():  # -> thermal.ThermalSetup (imported lazily: thermal imports the solver helpers)
    from harness.verification import thermal

    return thermal.ThermalSetup(t_gas=HOT_GAS_TEMPERATURE, t_particle=COLD_PARTICLE_TEMPERATURE,
                                cp_particle=HEATING_CP, solve_energy=False)


def heating_rate_reference(slip: float, eps: float, rho_gas: float, mu_gas: float) -> tuple[float, float]:
    """(1/tau, Nu) of a lumped bead in gas of fixed temperature: d(T_p - T_g)/dt =
    -(T_p - T_g)/tau, tau = m c_p / (h pi d^2), h = Nu k / d, Nu from Gunn (1978) at
    Re = eps rho |u - v| d / mu and Pr = c_p,g mu / k (harness.verification.thermal)."""
    from harness.verification import thermal

    s = ideal_gas_setup()
    re = ref.reynolds(eps, rho_gas, slip, DIAMETER, mu_gas)
    nu = thermal.gunn_nusselt(eps, re, s.cp_gas * mu_gas / s.kappa)
    h = nu * s.kappa / DIAMETER
    mass = ref.sphere_mass(DIAMETER, DENSITY)
    return h * np.pi * DIAMETER**2 / (mass * s.cp_particle), nu


def check_settling_ideal_gas(workdir: Path) -> list[CheckResult]:
    case, eps_cell, rho_ideal = build_ideal_gas_case()
    w_nominal = ref.terminal_velocity(eps_cell, DIAMETER, DENSITY, rho_ideal, case.mu_gas)
    folder = write_run_folder(workdir / "settling_ideal_gas", case, "settling_ideal_gas")
    try:
        run_case(folder, label="settling (ideal gas)")
    except SolverMissing as err:
        return [not_run(IDEAL_GAS, w_nominal, TOL, "m/s", str(err))]
    velocity, u_gas, eps_solver = _fall_at_the_end(folder, case)
    last_v = velocity.iloc[-1]
    w_ref = ref.terminal_velocity(eps_solver, DIAMETER, DENSITY, rho_ideal, case.mu_gas)
    w_reference_density = ref.terminal_velocity(eps_solver, DIAMETER, DENSITY, WRITTEN_REFERENCE_DENSITY, case.mu_gas)
    slip = float(u_gas - last_v["uy_0"])
    # heating while falling at the terminal slip (t >= AVERAGE_FROM): the measured
    # decay rate of T_g - T_p against Gunn's at the reference slip
    log = read_monitor(folder, "thermal")
    late = log[log["time"] >= AVERAGE_FROM]
    theta = HOT_GAS_TEMPERATURE - late["mean_particle_temperature"].to_numpy()
    t = late["time"].to_numpy()
    rate = float(np.log(theta[0] / theta[-1]) / (t[-1] - t[0]))
    rate_ref, nu = heating_rate_reference(w_ref, eps_solver, rho_ideal, case.mu_gas)
    rate_still, _ = heating_rate_reference(0.0, eps_solver, rho_ideal, case.mu_gas)
    heat = compare(MOVING_HEAT, rate, rate_ref, HEAT_TOL, "1/s",
                   detail=f"decay rate of T_g - T_p over {t[0]:.3g}..{t[-1]:.3g} s (T_p {late['mean_particle_temperature'].iloc[0]:.2f} -> "
                   f"{late['mean_particle_temperature'].iloc[-1]:.2f} K, gas {HOT_GAS_TEMPERATURE:g} K held) vs h pi d^2/(m c_p) "
                   f"with Gunn Nu {nu:.4f} at the reference slip {w_ref:.5f} m/s; a bead at rest would give "
                   f"{rate_still:.4g} 1/s ({100 * (rate_still / rate_ref - 1):+.1f}%)")
    return [heat, compare(IDEAL_GAS, slip, w_ref, TOL, "m/s",
                    detail=f"cfdDemRhoFoam, N2 at {HOT_GAS_TEMPERATURE:g} K: slip u_gas - u_p at t = {END_TIME} s vs the "
                    f"Gidaspow (Wen-Yu) balance at the ideal-gas density {rho_ideal:.4f} kg/m3 (p M / R T); with the "
                    f"written reference rhoGas {WRITTEN_REFERENCE_DENSITY} it would be {w_reference_density:.5f} m/s "
                    f"({100 * (w_reference_density / w_ref - 1):+.1f}%); particle {-last_v['uy_0']:.5f} m/s down, gas "
                    f"{u_gas:+.5f} m/s, eps {eps_solver:.5f}, Re {ref.reynolds(eps_solver, rho_ideal, w_ref, DIAMETER, case.mu_gas):.2f}")]
