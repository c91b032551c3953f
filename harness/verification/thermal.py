"""Thermal and reacting checks of cfdDemRhoFoam (issue 6), from monitors/thermal.csv:

1. lumped cooling: hot particles held fixed in a plug flow (one-cell cross-section,
   slip walls) of fixed gas temperature: T_p - T_g follows exp(-h A t / (m c_p)) with
   Gunn's h (Re, eps known exactly); relative error of T_p - T_g at t = 3 tau;
2. energy conservation: closed adiabatic box, hot particles falling into cold gas:
   max |H(t) - H(0)| / H_p(0) with H = particle + gas sensible enthalpy, and the
   particles must have lost more than 5 % of their initial enthalpy excess over the
   gas (a solver with h = 0 has no drift at all);
3. adsorption kinetics: (a) particles in gas of held composition and temperature:
   mean q(t) vs scipy solve_ivp of dq/dt = k (q_e - q)^n, max relative error;
   (b) closed box with the species solved: CO2 lost by the gas vs mass gained by
   the particles, relative to the mass adsorbed.

The run folders are verification beds (harness/verification/verification_case.py) with the
ideal-gas options of the run-folder builder given up front (``thermal_case``: 0/T,
0/<species>, thermophysicalProperties, absolute p, cfdDemRhoFoam)."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.integrate import solve_ivp

from harness.run_folder.options import SpeciesField, ThermalOptions
from harness.verification.liggghts import ContactSpec, ParticleType
from harness.verification.result import CheckResult, compare, not_run
from harness.verification.verification_case import Box, VerificationCase, write_run_folder
from harness.verification.solver import SolverFailed, SolverMissing, read_internal_field, read_monitor, run_case
from harness.toolchain_env import user_appbin

SOLVER = "cfdDemRhoFoam"
R_GAS = 8.314462  # J/mol/K, as OpenFOAM's RR / 1000
T_STD = 298.15  # K, reference of OpenFOAM's sensible enthalpy

LUMPED = "thermal_lumped_cooling"
ENERGY = "thermal_energy_conservation"
KINETICS = "adsorption_kinetics"
MASS = "adsorption_mass_balance"
MASS_BASIS = "adsorption_dry_mass_basis"
ADSORPTION_ENERGY = "adsorption_energy_balance"
LUMPED_TOL = 0.01
ENERGY_TOL = 1e-6
MIN_EXCHANGED = 0.05  # of the particles' initial enthalpy excess over the gas
KINETICS_TOL = 0.01
MASS_TOL = 1e-8
MASS_BASIS_TOL = 1e-6  # relative; the sums differ by rounding only
ADSORPTION_ENERGY_TOL = 0.01  # of the heat of adsorption released


# --- closures (pure functions, coupling/README.md "Thermal and reacting coupling") ---


def gunn_nusselt(eps: float, re: float, pr: float) -> float:
    """Gunn (1978): Nu = (7 - 10 eps + 5 eps^2)(1 + 0.7 Re^0.2 Pr^1/3)
    + (1.33 - 2.4 eps + 1.2 eps^2) Re^0.7 Pr^1/3."""
    pr3 = pr ** (1.0 / 3.0)
    return (7 - 10 * eps + 5 * eps**2) * (1 + 0.7 * re**0.2 * pr3) + (1.33 - 2.4 * eps + 1.2 * eps**2) * re**0.7 * pr3


@dataclass(frozen=True)
class AdsorptionLaw:
    """Report eqs. 7-9: dq/dt = k0 exp(-E_a/(R T)) (q_e - q)^n, q_e = a Y^b, q <= q_e."""

    k0: float = 1.5e-5
    activation_energy: float = -29.38e3
    order: float = 2.47
    qe_coefficient: float = 0.17
    qe_exponent: float = 0.3
    heat_of_adsorption: float = -6.82e5

    def qe(self, y: float) -> float:
        return self.qe_coefficient * y**self.qe_exponent

    def rate(self, q: float, temperature: float, y: float) -> float:
        u = self.qe(y) - q
        k = self.k0 * math.exp(-self.activation_energy / (R_GAS * temperature))
        return k * u**self.order if u > 0 else 0.0


def loading_reference(law: AdsorptionLaw, temperature: float, y: float, times: np.ndarray) -> np.ndarray:
    """q(t) from q(0) = 0 by scipy's solve_ivp (tight tolerances)."""
    sol = solve_ivp(lambda t, q: [law.rate(q[0], temperature, y)], (0.0, float(times[-1])), [0.0],
                    t_eval=times, method="LSODA", rtol=1e-10, atol=1e-14)
    return sol.y[0]


# --- run folders -------------------------------------------------------------------------


@dataclass(frozen=True)
class ThermalSetup:
    t_gas: float
    t_particle: float
    cp_particle: float
    pressure: float = 101325.0
    molar_mass: float = 0.028013
    cp_gas: float = 1041.0
    kappa: float = 0.0254
    closed: bool = False  # all six faces walls (adiabatic), else inlet/outlet open
    solve_energy: bool = True
    species_mass_fraction: float | None = None  # CO2 mass fraction (adsorption checks)
    solve_species: bool = True
    law: AdsorptionLaw | None = None


def _species(s: ThermalSetup) -> list[tuple[str, float, float, float]]:
    """(name, kg/mol, c_p, initial mass fraction)."""
    if s.species_mass_fraction is None:
        return [("N2", s.molar_mass, s.cp_gas, 1.0)]
    y = s.species_mass_fraction
    return [("N2", 0.028013, 1041.0, 1.0 - y), ("CO2", 0.04401, 846.0, y)]


def thermal_options(case: VerificationCase, s: ThermalSetup) -> ThermalOptions:
    """The ideal-gas part of a thermal verification bed (the builder's ThermalOptions):
    adiabatic walls, energy and species switchable, thermal.csv every coupling step."""
    species = _species(s)
    species_dictionary = None
    if s.species_mass_fraction is not None:
        law = s.law or AdsorptionLaw()
        species_dictionary = dict(
            carrier="N2", feed="CO2", diffusivity=16e-6, solveSpecies="yes" if s.solve_species else "no",
            adsorption=dict(model="fractionalOrder", k0=law.k0, Ea=law.activation_energy, n=law.order,
                            qeCoefficient=law.qe_coefficient, qeExponent=law.qe_exponent,
                            heatOfAdsorption=law.heat_of_adsorption),
        )
    return ThermalOptions(
        transport=dict(kappa=s.kappa, CpParticle=s.cp_particle, heatTransferModel="Gunn",
                       solveEnergy="yes" if s.solve_energy else "no"),
        gas_species=tuple((n, w, cp) for n, w, cp, _ in species),
        outlet_pressure=s.pressure, inlet_temperature=s.t_gas, initial_temperature=s.t_gas,
        wall_temperature=s.t_gas, particle_temperature=s.t_particle, log_interval=0.0,
        species_dictionary=species_dictionary,
        species_fields=tuple(SpeciesField(n, y0) for n, _, _, y0 in species),
        adsorption=s.species_mass_fraction is not None,
    )


def thermal_case(case: VerificationCase, s: ThermalSetup) -> VerificationCase:
    """The bed as an ideal-gas case: cfdDemRhoFoam, gas density from the ideal gas law,
    tight linear solvers (the conservation checks measure to 1e-8..1e-6)."""
    species = _species(s)
    rho = s.pressure * (species[0][1] if len(species) == 1 else 0.028013) / (R_GAS * s.t_gas)
    return replace(case, rho_gas=rho, thermal=thermal_options(case, s), closed=s.closed,
                   conservation_log=False, transported_solver="PBiCGStab", transported_tolerance=1e-14)


def write_thermal_folder(folder: Path, case: VerificationCase, setup: ThermalSetup, name: str) -> Path:
    return write_run_folder(folder, thermal_case(case, setup), name)


def _solver_missing() -> str | None:
    path = user_appbin() / SOLVER
    return None if path.is_file() else f"{path} not built (coupling/Allwmake)"


def _run(folder: Path, label: str) -> None:
    run_case(folder, label=label)


# --- check 1: lumped cooling -------------------------------------------------------------

GLASS = ParticleType(1.0e-3, 2500.0)
COLUMN_CELL = 2.0e-3


def lumped_case() -> tuple[VerificationCase, ThermalSetup, float]:
    """A 2 x 20 x 2 mm column of 2 mm cells, slip walls, U_sup = 0.5 m/s; one glass bead
    at the centre of every cell (all satellites inside: eps = 1 - V_p/V_cell in every
    cell, so the interstitial gas velocity is U_sup/eps everywhere)."""
    box = Box(COLUMN_CELL, 10 * COLUMN_CELL, COLUMN_CELL, 1, 10, 1)
    ys = [(j + 0.5) * COLUMN_CELL for j in range(10)]
    pos = np.array([[COLUMN_CELL / 2, y, COLUMN_CELL / 2] for y in ys])
    # The reference (check_lumped_cooling) takes Re from this plug flow, U_sup/eps,
    # not from the solver's velocity field, so a wrong gas velocity fails the check.
    u_sup = 0.5
    case = VerificationCase(
        box=box, types=[GLASS], contact=ContactSpec.from_collision_time(GLASS, 1e-4, 0.9, 0.9),
        particle_type=np.ones(len(pos), dtype=int), positions=pos,
        inlet_table=[(0.0, u_sup), (10.0, u_sup)], end_time=0.09, max_delta_t=5e-4,
        frozen=True, gas_slip_walls=True, mu_gas=1.75e-5,
    )
    # a small particle heat capacity makes tau = m c / (h A) about 27 ms
    setup = ThermalSetup(t_gas=293.15, t_particle=363.15, cp_particle=10.0, solve_energy=False)
    return case, setup, u_sup


def lumped_reference(case: VerificationCase, setup: ThermalSetup, gas_speed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(h W/m2/K, tau s) per particle from Gunn with eps = 1 - V_p / V_cell and
    Re = eps rho |u| d / mu (u the interstitial gas speed in the particle's cell)."""
    d = GLASS.diameter
    v_p = math.pi / 6 * d**3
    eps = 1 - v_p / case.box.cell_volume
    rho = setup.pressure * setup.molar_mass / (R_GAS * setup.t_gas)
    pr = setup.cp_gas * case.mu_gas / setup.kappa
    h = np.array([gunn_nusselt(eps, eps * rho * u * d / case.mu_gas, pr) * setup.kappa / d for u in gas_speed])
    tau = GLASS.mass * setup.cp_particle / (h * math.pi * d**2)
    return h, tau


def check_lumped_cooling(workdir: Path) -> list[CheckResult]:
    """Check 1 (issue 6)."""
    missing = _solver_missing()
    if missing:
        return [not_run(LUMPED, 0.0, LUMPED_TOL, "-", missing, "absolute")]
    case, setup, u_sup = lumped_case()
    folder = write_thermal_folder(workdir / "lumped_cooling", case, setup, "lumped_cooling")
    try:
        _run(folder, "lumped cooling")
    except (SolverFailed, SolverMissing) as err:
        return [not_run(LUMPED, 0.0, LUMPED_TOL, "-", str(err), "absolute")]
    log = read_monitor(folder, "thermal")
    # The reference is independent of the solver's flow field: plug flow, so the
    # interstitial speed is U_sup / eps in every cell (one particle per cell). The
    # solver's own cell speeds are reported beside it.
    u_cells = read_internal_field(folder / f"{case.end_time:g}" / "U")
    speed_solver = np.linalg.norm(u_cells.reshape(-1, 3), axis=1)
    eps = 1 - math.pi / 6 * GLASS.diameter**3 / case.box.cell_volume
    speed = np.full(len(case.positions), u_sup / eps)
    h, tau = lumped_reference(case, setup, speed)
    t = log["time"].to_numpy()
    theta = log["mean_particle_temperature"].to_numpy() - setup.t_gas
    t3 = 3 * float(np.mean(tau))
    theta_at = float(np.interp(t3, t, theta))
    theta_ref = float(np.mean((setup.t_particle - setup.t_gas) * np.exp(-t3 / tau)))
    err = abs(theta_at - theta_ref) / theta_ref
    return [compare(LUMPED, err, 0.0, LUMPED_TOL, "-", tolerance_kind="absolute",
                    detail=f"|dT_sim - dT_ref| / dT_ref of the mean particle at t = 3 tau = {t3:.4g} s "
                           f"(Gunn h {h.min():.4g} W/m2/K at plug-flow gas speed {speed[0]:.4g} m/s; "
                           f"solver cell speeds {speed_solver.min():.4g}..{speed_solver.max():.4g} m/s); "
                           f"dT_sim {theta_at:.6g} K, dT_ref {theta_ref:.6g} K")]


# --- check 2: energy conservation --------------------------------------------------------


def energy_case() -> tuple[VerificationCase, ThermalSetup]:
    """Closed adiabatic 8 x 16 x 8 mm box (4 x 8 x 4 cells), 32 hot glass beads in a
    lattice falling into cold gas."""
    box = Box(8e-3, 16e-3, 8e-3, 4, 8, 4)
    g = np.arange(4) * 2e-3 + 1e-3
    pos = np.array([[x, 10e-3 + y, z] for x in g for y in (0.0, 2e-3) for z in g])
    case = VerificationCase(
        box=box, types=[GLASS], contact=ContactSpec.from_collision_time(GLASS, 1e-4, 0.9, 0.9),
        particle_type=np.ones(len(pos), dtype=int), positions=pos,
        inlet_table=[(0.0, 0.0), (10.0, 0.0)], end_time=0.04, max_delta_t=2.5e-4, mu_gas=1.75e-5,
    )
    setup = ThermalSetup(t_gas=300.0, t_particle=400.0, cp_particle=84.0, closed=True)
    return case, setup


def energy_verdict(log: pd.DataFrame, enthalpy_excess: float) -> CheckResult:
    """Energy check from monitors/thermal.csv: the drift of H = H_p + H_g must stay
    below ENERGY_TOL H_p(0), AND the particles must have given the gas more than
    MIN_EXCHANGED of their initial enthalpy excess over the gas (m_p c_p (T_p(0) -
    T_g(0))): a solver exchanging no heat (h = 0) conserves H trivially and fails here.
    """
    total = (log["particle_enthalpy"] + log["gas_enthalpy"]).to_numpy()
    hp = log["particle_enthalpy"].to_numpy()
    hp0 = float(hp[0])
    drift = float(np.max(np.abs(total - total[0])) / abs(hp0))
    # Heat lost by the particles, from their own temperatures (not the solver's
    # heat_to_gas accumulator, which is reported beside it).
    exchanged = float(hp[0] - hp[-1]) / enthalpy_excess
    to_gas = float(log["heat_to_gas"].iloc[-1]) / enthalpy_excess
    result = compare(ENERGY, drift, 0.0, ENERGY_TOL, "-", tolerance_kind="absolute",
                     detail=f"max over {len(log)} steps of |H(t) - H(0)| / H_p(0) (sensible, T_ref {T_STD} K); "
                            f"heat lost by the particles {exchanged:.3g} of their initial excess "
                            f"m_p c_p (T_p - T_g) (must exceed {MIN_EXCHANGED:g}); heat_to_gas {to_gas:.3g} of it")
    if not exchanged > MIN_EXCHANGED:
        result = result.model_copy(update={
            "passed": False,
            "detail": f"no heat exchanged: only {exchanged:.3g} of the particles' initial enthalpy excess "
                      f"left them (must exceed {MIN_EXCHANGED:g}); " + result.detail,
        })
    return result


def check_energy_conservation(workdir: Path) -> list[CheckResult]:
    missing = _solver_missing()
    if missing:
        return [not_run(ENERGY, 0.0, ENERGY_TOL, "-", missing, "absolute")]
    case, setup = energy_case()
    folder = write_thermal_folder(workdir / "energy_conservation", case, setup, "energy_conservation")
    try:
        _run(folder, "energy conservation")
    except (SolverFailed, SolverMissing) as err:
        return [not_run(ENERGY, 0.0, ENERGY_TOL, "-", str(err), "absolute")]
    excess = len(case.positions) * case.types[0].mass * setup.cp_particle * (setup.t_particle - setup.t_gas)
    return [energy_verdict(read_monitor(folder, "thermal"), excess)]


# --- check 3: adsorption -----------------------------------------------------------------

ZEOLITE = ParticleType(1.9e-3, 1100.0)
# k0 raised 1000x over the report's so that q nears q_e within the short run
FAST_LAW = AdsorptionLaw(k0=1.5e-2)
Y_CO2_MOLE = 0.4


def _co2_mass_fraction(x: float) -> float:
    return x * 0.04401 / (x * 0.04401 + (1 - x) * 0.028013)


def adsorption_case(closed: bool) -> tuple[VerificationCase, ThermalSetup]:
    """8 fixed zeolite beads in a 16 x 16 x 16 mm box (4^3 cells); (a) gas composition and
    temperature held, huge particle heat capacity (T_p fixed): q(t) is the ODE's; (b)
    closed box, species solved: gas CO2 inventory vs particle mass."""
    box = Box(16e-3, 16e-3, 16e-3, 4, 4, 4)
    g = (6e-3, 10e-3)
    pos = np.array([[x, y, z] for x in g for y in g for z in g])
    case = VerificationCase(
        box=box, types=[ZEOLITE], contact=ContactSpec.from_collision_time(ZEOLITE, 1e-4, 0.9, 0.9),
        particle_type=np.ones(len(pos), dtype=int), positions=pos,
        inlet_table=[(0.0, 0.0), (10.0, 0.0)], end_time=0.3 if not closed else 0.05, max_delta_t=1e-3,
        frozen=True, mu_gas=1.782e-5,
    )
    setup = ThermalSetup(
        t_gas=297.0, t_particle=297.0, cp_particle=1e9 if not closed else 760.0, closed=closed,
        kappa=0.0259, solve_energy=closed, species_mass_fraction=_co2_mass_fraction(Y_CO2_MOLE),
        solve_species=closed, law=FAST_LAW,
    )
    return case, setup


def check_adsorption(workdir: Path) -> list[CheckResult]:
    missing = _solver_missing()
    if missing:
        return [not_run(KINETICS, 0.0, KINETICS_TOL, "-", missing, "absolute"),
                not_run(MASS, 0.0, MASS_TOL, "-", missing, "absolute")]
    results: list[CheckResult] = []
    case, setup = adsorption_case(closed=False)
    folder = write_thermal_folder(workdir / "adsorption_kinetics", case, setup, "adsorption_kinetics")
    try:
        _run(folder, "adsorption kinetics")
        log = read_monitor(folder, "thermal")
        t = log["time"].to_numpy()
        q = log["mean_loading"].to_numpy()
        q_ref = loading_reference(FAST_LAW, setup.t_particle, Y_CO2_MOLE, t)
        sel = t > 0
        err = float(np.max(np.abs(q[sel] - q_ref[sel]) / q_ref[sel]))
        results.append(compare(KINETICS, err, 0.0, KINETICS_TOL, "-", tolerance_kind="absolute",
                               detail=f"max over {int(sel.sum())} steps of |q - q_ref| / q_ref; q(end) {q[-1]:.5g}, "
                                      f"q_e {FAST_LAW.qe(Y_CO2_MOLE):.5g} (Y_CO2 {Y_CO2_MOLE}, T {setup.t_particle} K, "
                                      f"k0 {FAST_LAW.k0:g} 1/s)"))
    except (SolverFailed, SolverMissing) as err_:
        results.append(not_run(KINETICS, 0.0, KINETICS_TOL, "-", str(err_), "absolute"))
    case, setup = adsorption_case(closed=True)
    folder = write_thermal_folder(workdir / "adsorption_mass", case, setup, "adsorption_mass")
    try:
        _run(folder, "adsorption mass balance")
        log = read_monitor(folder, "thermal")
        gas_lost = float(log["gas_feed_mass"].iloc[0] - log["gas_feed_mass"].iloc[-1])
        gained = float(log["particle_mass"].iloc[-1] - log["particle_mass"].iloc[0])
        err = abs(gas_lost - gained) / gained
        results.append(compare(MASS, err, 0.0, MASS_TOL, "-", tolerance_kind="absolute",
                               detail=f"closed box: gas CO2 lost {gas_lost:.6g} kg, particles gained {gained:.6g} kg"))
        results.append(adsorbed_mass_verdict(log, len(case.positions) * ZEOLITE.mass))
        results.append(adsorption_energy_verdict(log, FAST_LAW.heat_of_adsorption))
    except (SolverFailed, SolverMissing) as err_:
        results += [not_run(MASS, 0.0, MASS_TOL, "-", str(err_), "absolute"),
                    not_run(MASS_BASIS, 0.0, MASS_BASIS_TOL, "-", str(err_), "absolute"),
                    not_run(ADSORPTION_ENERGY, 0.0, ADSORPTION_ENERGY_TOL, "-", str(err_), "absolute")]
    return results


def adsorbed_mass_verdict(log: pd.DataFrame, dry_mass: float) -> CheckResult:
    """The loading q is kg CO2 per kg of dry adsorbent (report eq. 7), so beads of dry
    mass m_s that go from mean loading q(0) to q(t) gain m_s (q(t) - q(0)) whatever
    their loading: the particles' mass gain against the dry mass of the check's beads
    (rho_s V from its own particle type, not the solver's masses) times the change of
    the solver's mean loading. A wet basis (m_p instead of m_p/(1+q)) gains more."""
    gained = float(log["particle_mass"].iloc[-1] - log["particle_mass"].iloc[0])
    dq = float(log["mean_loading"].iloc[-1] - log["mean_loading"].iloc[0])
    expected = dry_mass * dq
    result = compare(MASS_BASIS, gained / expected - 1.0 if expected > 0 else math.nan, 0.0, MASS_BASIS_TOL, "-",
                     tolerance_kind="absolute",
                     detail=f"closed box: particles gained {gained:.6g} kg vs dry mass {dry_mass:.6g} kg x mean "
                            f"loading change {dq:.5g} = {expected:.6g} kg")
    if not dq > 0.01:
        result = result.model_copy(update={"passed": False,
                                           "detail": f"no loading: q changed by {dq:.3g} only; " + result.detail})
    return result


def adsorption_energy_verdict(log: pd.DataFrame, heat_of_adsorption: float) -> CheckResult:
    """Closed adiabatic box with adsorption: the adsorbed CO2 leaves the gas with the gas's
    enthalpy h_g and enters the bead with h_g - dH_ads (dH_ads < 0, exothermic), so
    H_p + H_g + dH_ads (M_ads(t) - M_ads(0)) is conserved (first law; M_ads from the
    gas's CO2 inventory, dH_ads the input of the check, report eq. 10). Its drift is
    measured against the heat released, -dH_ads M_ads: a solver that drops or doubles
    the heat of adsorption misses by 100 %."""
    adsorbed = (log["gas_feed_mass"].iloc[0] - log["gas_feed_mass"]).to_numpy()
    total = (log["particle_enthalpy"] + log["gas_enthalpy"]).to_numpy() + heat_of_adsorption * adsorbed
    released = -heat_of_adsorption * float(adsorbed[-1])
    drift = float(np.max(np.abs(total - total[0]))) / released if released > 0 else math.nan
    return compare(ADSORPTION_ENERGY, drift, 0.0, ADSORPTION_ENERGY_TOL, "-", tolerance_kind="absolute",
                   detail=f"max over {len(log)} steps of |H_p + H_g + dH_ads M_ads - (same at t=0)| / heat released "
                          f"{released:.4g} J (dH_ads {heat_of_adsorption:g} J/kg, M_ads {adsorbed[-1]:.4g} kg from the "
                          f"gas CO2 inventory); H_p + H_g rose by {float(total[-1] - total[0] + released):.4g} J")
