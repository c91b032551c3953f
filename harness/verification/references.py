"""Analytic references for the verification checks (pure functions, SI units).

Separate from harness.spec.particle_physics on purpose: the run-folder writers take the
contact law from there, and the checks compare the solvers' collisions with what is
derived here again from the equations (its own effective mass, k_n and eta_n, and
the restitution and duration that follow from them). A mistake in the writers' copy
then shows up as a failed check instead of being shared by the reference.

Equations:
- contact stiffness and damping: report eq. (2) (small-scale validation report,
  chapter 2) with the effective mass m_eff = m_i m_j / (m_i + m_j), and the
  linear spring-dashpot restitution e = exp(-pi eta / (2 m_eff omega_d)).
- Gidaspow drag (Gidaspow 1994; coupling/README.md, "Drag"): Ergun (1952) and
  Wen & Yu (1966), blended continuously as MFIX-Exa does (the cases' law) or
  switched sharply at eps = 0.8.
- Ergun (1952) pressure drop per unit bed length.
"""

from __future__ import annotations

import math

from scipy.optimize import brentq

GRAVITY = 9.81
GIDASPOW_SWITCH = 0.8
GIDASPOW_BLEND_SLOPE = 262.5  # 150 x 1.75


def sphere_volume(diameter: float) -> float:
    return math.pi / 6.0 * diameter**3


def sphere_mass(diameter: float, density: float) -> float:
    return density * sphere_volume(diameter)


def effective_mass(m_i: float, m_j: float | None) -> float:
    """m_i m_j / (m_i + m_j); a wall (m_j None) has infinite mass, so m_eff = m_i."""
    if m_j is None:
        return m_i
    return m_i * m_j / (m_i + m_j)


def spring_stiffness(m_eff: float, tau_coll: float, restitution: float) -> float:
    """k_n from report eq. (2) with eta_n chosen for the restitution e:
    k_n = m_eff (pi^2 + ln^2 e) / tau_coll^2."""
    ln_e = math.log(restitution)
    return m_eff * (math.pi**2 + ln_e**2) / tau_coll**2


def normal_damping(m_eff: float, k_n: float, restitution: float) -> float:
    """eta_n = 2 sqrt(m_eff k_n) (-ln e) / sqrt(pi^2 + ln^2 e) (contracts/RUN_FOLDER.md)."""
    ln_e = math.log(restitution)
    return 2.0 * math.sqrt(m_eff * k_n) * (-ln_e) / math.sqrt(math.pi**2 + ln_e**2)


def collision_duration(m_eff: float, k_n: float, eta_n: float) -> float:
    """Report eq. (2): tau = pi / sqrt(k_n/m_eff - (eta_n / (2 m_eff))^2)."""
    omega2 = k_n / m_eff - (eta_n / (2.0 * m_eff)) ** 2
    if omega2 <= 0.0:
        raise ValueError("overdamped contact: no finite collision duration")
    return math.pi / math.sqrt(omega2)


def spring_dashpot_restitution(m_eff: float, k_n: float, eta_n: float) -> float:
    """Linear spring-dashpot restitution without force limiting:
    e = exp(-eta_n tau / (2 m_eff))."""
    return math.exp(-eta_n * collision_duration(m_eff, k_n, eta_n) / (2.0 * m_eff))


def reynolds(void_fraction: float, rho_gas: float, slip: float, diameter: float, mu_gas: float) -> float:
    """Particle Reynolds number as in the Gidaspow law: Re = eps rho |u - v| d / mu."""
    return void_fraction * rho_gas * slip * diameter / mu_gas


def wen_yu_drag_coefficient(re: float) -> float:
    """Schiller-Naumann form used by Wen-Yu: 24/Re (1 + 0.15 Re^0.687), 0.44 above Re = 1000."""
    if re >= 1000.0:
        return 0.44
    return 24.0 / re * (1.0 + 0.15 * re**0.687)


def ergun_beta(void_fraction: float, slip: float, diameter: float, rho_gas: float, mu_gas: float) -> float:
    """Ergun (1952) beta = 150 (1-eps)^2 mu / (eps d^2) + 1.75 (1-eps) rho |u-v| / d."""
    eps = void_fraction
    return 150.0 * (1.0 - eps) ** 2 * mu_gas / (eps * diameter**2) + 1.75 * (1.0 - eps) * rho_gas * slip / diameter


def wen_yu_beta(void_fraction: float, slip: float, diameter: float, rho_gas: float, mu_gas: float) -> float:
    """Wen & Yu (1966) beta = 0.75 Cd eps (1-eps) rho |u-v| eps^-2.65 / d."""
    eps = void_fraction
    if slip <= 0.0:
        # Limit slip -> 0 of the Stokes branch: 0.75 * 24 mu (1-eps) eps^-2.65 / d^2.
        return 18.0 * mu_gas * (1.0 - eps) * eps**-2.65 / diameter**2
    cd = wen_yu_drag_coefficient(reynolds(eps, rho_gas, slip, diameter, mu_gas))
    return 0.75 * cd * eps * (1.0 - eps) * rho_gas * slip * eps**-2.65 / diameter


def wen_yu_weight(void_fraction: float, blended: bool = True) -> float:
    """Weight phi of Wen-Yu in Gidaspow's beta = (1 - phi) beta_Ergun + phi beta_WenYu:
    MFIX-Exa's blend phi = arctan(262.5 (eps - 0.8)) / pi + 0.5 (`GidaspowBlended`, the
    cases' law), or the textbook step at eps = 0.8 (`GidaspowSharp`, Wen-Yu at 0.8)."""
    if blended:
        return math.atan(GIDASPOW_BLEND_SLOPE * (void_fraction - GIDASPOW_SWITCH)) / math.pi + 0.5
    return 0.0 if void_fraction < GIDASPOW_SWITCH else 1.0


def gidaspow_beta(
    void_fraction: float, slip: float, diameter: float, rho_gas: float, mu_gas: float, blended: bool = True
) -> float:
    """Interphase momentum coefficient beta (kg m^-3 s^-1, per unit mixture volume)."""
    phi = wen_yu_weight(void_fraction, blended)
    beta = 0.0
    if phi < 1.0:
        beta += (1.0 - phi) * ergun_beta(void_fraction, slip, diameter, rho_gas, mu_gas)
    if phi > 0.0:
        beta += phi * wen_yu_beta(void_fraction, slip, diameter, rho_gas, mu_gas)
    return beta


def particle_drag_force(
    void_fraction: float, slip: float, diameter: float, rho_gas: float, mu_gas: float, blended: bool = True
) -> float:
    """Drag on one particle, F = beta V_p / (1 - eps) |u - v| (coupling/README.md, "Drag")."""
    beta = gidaspow_beta(void_fraction, slip, diameter, rho_gas, mu_gas, blended)
    return beta * sphere_volume(diameter) / (1.0 - void_fraction) * slip


def terminal_velocity(
    void_fraction: float,
    diameter: float,
    rho_particle: float,
    rho_gas: float,
    mu_gas: float,
    gravity: float = GRAVITY,
    blended: bool = True,
) -> float:
    """Settling speed where drag balances weight minus the pressure-gradient
    (buoyancy) force V_p rho_gas g of hydrostatic gas: solved with brentq."""
    net_weight = (rho_particle - rho_gas) * sphere_volume(diameter) * gravity

    def residual(slip: float) -> float:
        return particle_drag_force(void_fraction, slip, diameter, rho_gas, mu_gas, blended) - net_weight

    upper = 1.0
    while residual(upper) < 0.0:
        upper *= 2.0
        if upper > 1e4:
            raise ValueError("no terminal velocity below 1e4 m/s")
    return float(brentq(residual, 1e-12, upper, xtol=1e-14, rtol=1e-12))


def stokes_terminal_velocity(
    diameter: float, rho_particle: float, rho_gas: float, mu_gas: float, gravity: float = GRAVITY
) -> float:
    """Stokes' law: w = (rho_p - rho_g) g d^2 / (18 mu)."""
    return (rho_particle - rho_gas) * gravity * diameter**2 / (18.0 * mu_gas)


def ergun_pressure_gradient(
    superficial_velocity: float, void_fraction: float, diameter: float, rho_gas: float, mu_gas: float
) -> float:
    """Ergun (1952): -dp/dx = 150 mu (1-eps)^2 U / (eps^3 d^2) + 1.75 rho (1-eps) U^2 / (eps^3 d).
    (Identical to the Ergun branch of Gidaspow with model A: eps grad p = beta U / eps.)"""
    eps, u = void_fraction, superficial_velocity
    viscous = 150.0 * mu_gas * (1.0 - eps) ** 2 * u / (eps**3 * diameter**2)
    inertial = 1.75 * rho_gas * (1.0 - eps) * u * abs(u) / (eps**3 * diameter)
    return viscous + inertial


def fluidized_bed_pressure_drop(
    particle_mass_total: float, rho_particle: float, rho_gas: float, area: float, gravity: float = GRAVITY
) -> float:
    """(bed weight - buoyancy) / area = M g (1 - rho_g / rho_p) / A."""
    return particle_mass_total * gravity * (1.0 - rho_gas / rho_particle) / area
