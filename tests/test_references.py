"""Analytic references of the verification checks against hand-checkable values."""

from __future__ import annotations

import math

import pytest

from harness.verification import references as ref

MU, RHO_G = 1.8e-5, 1.2


def test_muller_spring_stiffness_matches_report_table_1() -> None:
    # Report table 1: k_n = 440 N/m for d 1.2 mm, rho 1000, e 0.95, tau 1e-4 s.
    m = ref.sphere_mass(1.2e-3, 1000.0)
    k_n = ref.spring_stiffness(ref.effective_mass(m, m), 1e-4, 0.95)
    assert k_n == pytest.approx(440.0, rel=0.03)


def test_link_spring_stiffness_matches_report_table_2() -> None:
    m = ref.sphere_mass(4.04e-3, 2526.0)
    assert ref.spring_stiffness(ref.effective_mass(m, m), 1e-4, 0.97) == pytest.approx(4.3e4, rel=0.03)


def test_eq2_round_trip_gives_tau_and_e() -> None:
    m_eff = 4.5e-7
    k_n = ref.spring_stiffness(m_eff, 1e-4, 0.9)
    eta = ref.normal_damping(m_eff, k_n, 0.9)
    assert ref.collision_duration(m_eff, k_n, eta) == pytest.approx(1e-4, rel=1e-12)
    assert ref.spring_dashpot_restitution(m_eff, k_n, eta) == pytest.approx(0.9, rel=1e-12)


def test_wall_has_infinite_mass() -> None:
    assert ref.effective_mass(2.0, None) == 2.0
    assert ref.effective_mass(2.0, 2.0) == 1.0


def test_ergun_textbook_case() -> None:
    # d 1 mm, eps 0.4, air, U 0.1 m/s, by hand:
    # 150*1.8e-5*0.36*0.1/(0.064*1e-6) = 1518.75; 1.75*1.2*0.6*0.01/(0.064*1e-3) = 196.875
    assert ref.ergun_pressure_gradient(0.1, 0.4, 1e-3, RHO_G, MU) == pytest.approx(1715.625, rel=1e-12)


def test_ergun_equals_gidaspow_ergun_branch_with_model_a() -> None:
    # Model A, fixed bed: eps dp/dx = beta (U/eps)  ->  dp/dx = beta U / eps^2.
    eps, u, d = 0.45, 0.2, 5e-4
    beta = ref.gidaspow_beta(eps, u / eps, d, RHO_G, MU, blended=False)
    assert beta * u / eps**2 == pytest.approx(ref.ergun_pressure_gradient(u, eps, d, RHO_G, MU), rel=1e-12)


def test_wen_yu_terminal_velocity_in_stokes_limit() -> None:
    # Re << 1: beta -> 18 mu (1-eps) eps^-2.65 / d^2, so w = w_Stokes eps^2.65
    # (to within the 0.15 Re^0.687 correction, here ~0.1 %).
    d, rho_p, eps = 1e-5, 1000.0, 0.9
    w = ref.terminal_velocity(eps, d, rho_p, RHO_G, MU, blended=False)
    expected = ref.stokes_terminal_velocity(d, rho_p, RHO_G, MU) * eps**2.65
    assert w == pytest.approx(expected, rel=2e-3)
    re = ref.reynolds(eps, RHO_G, w, d, MU)
    assert re < 0.01


def test_terminal_velocity_balances_net_weight() -> None:
    d, rho_p, eps = 1.2e-3, 1000.0, 0.99
    w = ref.terminal_velocity(eps, d, rho_p, RHO_G, MU)
    net = (rho_p - RHO_G) * ref.sphere_volume(d) * ref.GRAVITY
    assert ref.particle_drag_force(eps, w, d, RHO_G, MU) == pytest.approx(net, rel=1e-9)
    assert 3.0 < w < 6.0  # Re ~ 350: well below Stokes' 43 m/s


def test_gidaspow_sharp_switch_is_at_eps_0_8() -> None:
    below = ref.gidaspow_beta(0.7999999, 0.5, 1e-3, RHO_G, MU, blended=False)
    at = ref.gidaspow_beta(0.8, 0.5, 1e-3, RHO_G, MU, blended=False)
    # The textbook law is discontinuous at the switch; the Wen-Yu side must be used at 0.8.
    wen_yu = 0.75 * ref.wen_yu_drag_coefficient(0.8 * RHO_G * 0.5 * 1e-3 / MU) * 0.8 * 0.2 * RHO_G * 0.5 * 0.8**-2.65 / 1e-3
    assert at == pytest.approx(wen_yu, rel=1e-12)
    assert below != pytest.approx(at, rel=1e-3)


def test_gidaspow_blend_is_the_mean_at_eps_0_8_and_continuous() -> None:
    slip, d = 0.5, 1e-3
    ergun = ref.ergun_beta(0.8, slip, d, RHO_G, MU)
    wen_yu = ref.wen_yu_beta(0.8, slip, d, RHO_G, MU)
    assert ref.gidaspow_beta(0.8, slip, d, RHO_G, MU) == pytest.approx(0.5 * (ergun + wen_yu), rel=1e-12)
    below = ref.gidaspow_beta(0.8 - 1e-9, slip, d, RHO_G, MU)
    above = ref.gidaspow_beta(0.8 + 1e-9, slip, d, RHO_G, MU)
    assert above == pytest.approx(below, rel=1e-6)
    # phi = arctan(262.5 (eps - 0.8)) / pi + 0.5: 0.0121 of Wen-Yu at eps = 0.7
    assert ref.wen_yu_weight(0.7) == pytest.approx(0.0121202, abs=1e-7)


def test_drag_coefficient_above_re_1000() -> None:
    assert ref.wen_yu_drag_coefficient(5000.0) == 0.44
    assert ref.wen_yu_drag_coefficient(1.0) == pytest.approx(24 * 1.15)


def test_fluidized_bed_pressure_drop() -> None:
    # 1 kg of particles of rho 1000 on 0.01 m^2 in air: 9.81 * (1 - 0.0012) / 0.01 Pa
    assert ref.fluidized_bed_pressure_drop(1.0, 1000.0, RHO_G, 0.01) == pytest.approx(981.0 * 0.9988)


def test_overdamped_contact_raises() -> None:
    with pytest.raises(ValueError):
        ref.collision_duration(1.0, 1.0, 10.0)
    assert math.isfinite(ref.collision_duration(1.0, 1.0, 1.0))


def test_dpmfoam_contact_matches_liggghts_stiffness() -> None:
    """The bench's DPMFoam contact (pairSpringSliderDashpot, b = 1) reproduces the
    LIGGGHTS k_n for particle pairs (R = d/4) and walls (R = d/2), so both codes
    have the same undamped collision duration (report eq. 2 with eta = 0)."""
    from harness.benchmark import dpmfoam
    from harness.benchmark import muller as bed

    c = dpmfoam.contact_coefficients()
    d, nu, nu_w = bed.PARTICLE.diameter, dpmfoam.POISSON, dpmfoam.WALL_POISSON
    e_star_pair = c["youngsModulus"] / (2.0 * (1.0 - nu**2))
    assert 4.0 / 3.0 * math.sqrt(d / 4.0) * e_star_pair == pytest.approx(bed.CONTACT.k_n, rel=1e-12)
    e_star_wall = 1.0 / ((1.0 - nu**2) / c["youngsModulus"] + (1.0 - nu_w**2) / c["wallYoungsModulus"])
    assert 4.0 / 3.0 * math.sqrt(d / 2.0) * e_star_wall == pytest.approx(bed.CONTACT.k_n, rel=1e-12)
    assert c["collision_duration_undamped"] == pytest.approx(bed.TAU_COLL, rel=0.002)
