"""C++ unit test of the drag laws: coupling/tests/dragModelTest constructs each law
through dragModel::New (as the solvers do from couplingProperties) and prints K_p for
given eps and slip; compared here with the Gidaspow formulas of
harness/verification/references.py and the Beetstra formula below (coupling/README.md,
"Drag"), independent Python evaluations: K_p = beta V_p / (1 - eps)."""

from __future__ import annotations

import math
import subprocess

import pytest

from fixtures.built import require_built

from harness.toolchain_env import foam_environment
from harness.verification import references as ref

pytestmark = pytest.mark.toolchain

RHO_G, MU_G, D_P = 1.2, 1.8e-5, 1e-3
EPS = (0.6, 0.79, 0.8, 0.81, 0.95)
# Re = eps rho slip d / mu from 2.7 to 1270: both Wen-Yu Cd branches (Re = 1000)
SLIPS = (0.05, 0.5, 5.0, 20.0)


def run_drag_test(model: str, eps: list[float], slips: list[float], d: float = D_P,
                  extra: tuple[str, ...] = ()) -> subprocess.CompletedProcess[str]:
    exe = require_built("dragModelTest")
    cmd = [str(exe), "-dragModel", model, "-rho", repr(RHO_G), "-mu", repr(MU_G), "-d", repr(d),
           "-eps", "(" + " ".join(repr(e) for e in eps) + ")", "-slip", "(" + " ".join(repr(s) for s in slips) + ")",
           *extra]
    return subprocess.run(cmd, env=foam_environment(), capture_output=True, text=True, timeout=60)


def drag_k(model: str, eps: list[float], slips: list[float], d: float = D_P) -> dict[tuple[float, float], float]:
    proc = run_drag_test(model, eps, slips, d)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    rows = [line.split()[1:] for line in proc.stdout.splitlines() if line.startswith("K ")]
    assert len(rows) == len(eps) * len(slips), proc.stdout
    return {(float(e), float(s)): float(k) for e, s, k in rows}


def k_formula(eps: float, slip: float, blended: bool, d: float = D_P) -> float:
    beta = ref.gidaspow_beta(eps, slip, d, RHO_G, MU_G, blended=blended)
    return beta * ref.sphere_volume(d) / (1.0 - eps)


@pytest.mark.parametrize("model, blended", [("GidaspowBlended", True), ("GidaspowSharp", False)])
def test_drag_law_equals_formula(model: str, blended: bool) -> None:
    k = drag_k(model, list(EPS), list(SLIPS))
    assert ref.reynolds(0.95, RHO_G, 20.0, D_P, MU_G) > 1000 > ref.reynolds(0.95, RHO_G, 5.0, D_P, MU_G)
    for (eps, slip), value in k.items():
        expected = k_formula(eps, slip, blended)
        assert value == pytest.approx(expected, rel=1e-10, abs=0), f"{model} eps {eps} slip {slip}: {value} vs {expected}"


def test_blended_law_is_continuous_at_0_8_and_sharp_law_jumps() -> None:
    """Across eps = 0.8 +- 1e-9 the blend changes K by < 1e-6 relative (slope of phi:
    262.5/pi per unit eps); the textbook switch jumps by more than 2 % at every slip
    (2.9 % at slip 0.05 m/s, where Ergun and Wen-Yu nearly agree at 0.8),
    so the comparison would see a discontinuity."""
    eps = [0.8 - 1e-9, 0.8 + 1e-9]
    for model, continuous in (("GidaspowBlended", True), ("GidaspowSharp", False)):
        k = drag_k(model, eps, list(SLIPS))
        for slip in SLIPS:
            below, above = k[(eps[0], slip)], k[(eps[1], slip)]
            jump = abs(above - below) / below
            assert (jump < 1e-6) if continuous else (jump > 0.02), f"{model} slip {slip}: jump {jump:.3g}"


def test_volume_fraction_clipped_at_0_2_for_the_drag() -> None:
    """An over-packed cell (eps < 0.2) gets the drag of eps = 0.2, not an unbounded Ergun."""
    k = drag_k("GidaspowBlended", [0.05, 0.2], [0.5])
    assert k[(0.05, 0.5)] == pytest.approx(k[(0.2, 0.5)], rel=1e-14, abs=0)
    assert k[(0.2, 0.5)] == pytest.approx(k_formula(0.2, 0.5, True), rel=1e-10, abs=0)


def test_lone_particle_is_stokes_drag() -> None:
    """eps = 1, slip -> 0: K_p -> 3 pi mu d, times the blend's Wen-Yu weight
    phi(1) = arctan(52.5)/pi + 0.5 plus (1 - phi) of Ergun's inertial term (-> 0).
    At slip 1e-9 (Re = 6.7e-8) Wen-Yu's 0.15 Re^0.687 adds 1.76e-6 (rel. tolerance
    3e-6; the former 1e-6 held only through pytest.approx's default abs = 1e-12)."""
    k = drag_k("GidaspowBlended", [1.0], [1e-9])[(1.0, 1e-9)]
    phi = math.atan(262.5 * 0.2) / math.pi + 0.5
    assert k == pytest.approx(phi * 3 * math.pi * MU_G * D_P, rel=3e-6, abs=0)


def test_unknown_drag_model_names_the_valid_ones() -> None:
    exe = require_built("dragModelTest")
    proc = subprocess.run([str(exe), "-dragModel", "Gidaspow", "-rho", "1.2", "-mu", "1.8e-5", "-d", "1e-3",
                           "-eps", "(0.5)", "-slip", "(0.1)"], env=foam_environment(), capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode != 0
    out = proc.stdout + proc.stderr
    assert "Unknown dragModel Gidaspow" in out, out[-2000:]
    assert all(name in out for name in ("Beetstra", "GidaspowBlended", "GidaspowSharp")), out[-2000:]


@pytest.mark.parametrize("model", ["Beetstra", "GidaspowBlended", "GidaspowSharp"])
def test_a_coeffs_dictionary_is_refused(model: str) -> None:
    """None of the laws has coefficients: `<name>Coeffs` in couplingProperties is an
    error (coupledRun's key check lets that one name through for the model to judge)."""
    proc = run_drag_test(model, [0.6], [0.1], extra=("-coeffs",))
    assert proc.returncode != 0, proc.stdout[-2000:]
    out = proc.stdout + proc.stderr
    assert f"{model} has no coefficients: remove {model}Coeffs" in out, out[-2000:]
    assert drag_k(model, [0.6], [0.1])  # the same call without -coeffs runs


# Beetstra, van der Hoef & Kuipers (2007), monodisperse, as published (coupling/README.md,
# "Drag"; the C++ multiplies the bracket through by Re^((1 + 4 phi)/2), this is the plain form).
def beetstra_f(phi: float, re: float) -> float:
    eps = 1.0 - phi
    stokes = 10.0 * phi / eps**2 + eps**2 * (1.0 + 1.5 * math.sqrt(phi))
    bracket = (1.0 / eps + 3.0 * phi * eps + 8.4 * re**-0.343) / (1.0 + 10.0 ** (3.0 * phi) * re ** (-(1.0 + 4.0 * phi) / 2.0))
    return stokes + 0.413 * re / (24.0 * eps**2) * bracket


def beetstra_k(eps: float, re: float, d: float = D_P) -> float:
    """K_p = beta V_p / (1 - eps) with beta = 18 mu eps (1 - eps) F / d^2: F is the drag
    without the mean pressure-gradient force over 3 pi mu d eps |u - v| (Beetstra.H)."""
    beta = 18.0 * MU_G * eps * (1.0 - eps) * beetstra_f(1.0 - eps, re) / d**2
    return beta * ref.sphere_volume(d) / (1.0 - eps)


BEETSTRA_EPS = (0.4, 0.6, 0.8, 0.95)
BEETSTRA_RE = (0.1, 10.0, 100.0, 1000.0)


def slip_for(eps: float, re: float) -> float:
    return re * MU_G / (eps * RHO_G * D_P)


def test_beetstra_equals_the_published_formula() -> None:
    """K_p of `dragModel Beetstra;` at eps 0.4-0.95 and Re = eps rho |u-v| d / mu from
    0.1 to 1000 equals the published formula evaluated here to 1e-10 relative (the C++
    and this form differ by rounding only, ~1e-15)."""
    worst = 0.0
    for eps in BEETSTRA_EPS:
        slips = [slip_for(eps, re) for re in BEETSTRA_RE]
        k = drag_k("Beetstra", [eps], slips)
        assert len(k) == len(BEETSTRA_RE)
        for re, slip in zip(BEETSTRA_RE, slips):
            assert ref.reynolds(eps, RHO_G, slip, D_P, MU_G) == pytest.approx(re, rel=1e-12, abs=0)
            value, expected = k[(eps, slip)], beetstra_k(eps, re)
            worst = max(worst, abs(value / expected - 1.0))
            assert value == pytest.approx(expected, rel=1e-10, abs=0), f"eps {eps} Re {re}: {value} vs {expected}"
    print(f"Beetstra K_p max relative deviation from the formula: {worst:.3g}")


def test_beetstra_lone_particle_is_stokes_drag() -> None:
    """eps = 0.999999, Re = 1e-6: K_p / (3 pi mu d) = eps F = 1 + 1.5 sqrt(phi) + O(phi):
    1.0015 (the law's dilute term 1.5 sqrt(phi) = 1.5e-3; 10 phi/eps - 3 phi and the
    inertial part, 1.6e-8, add 7e-6). At eps = 1, zero slip, it is Stokes' drag exactly
    (the Re^s form keeps Re = 0 finite)."""
    eps, re = 0.999999, 1e-6
    stokes = 3.0 * math.pi * MU_G * D_P
    slip = slip_for(eps, re)
    k = drag_k("Beetstra", [eps], [slip])[(eps, slip)]
    phi = 1.0 - eps
    assert abs(k / stokes - 1.0 - 1.5 * math.sqrt(phi)) < 1e-5, k / stokes
    assert k == pytest.approx(beetstra_k(eps, re), rel=1e-10, abs=0)
    assert drag_k("Beetstra", [1.0], [0.0])[(1.0, 0.0)] == pytest.approx(stokes, rel=1e-14, abs=0)


def test_beetstra_dense_stokes_limit_is_carman_kozeny() -> None:
    """The convention check that does not reuse the formula above: at eps = 0.4 and Re ->
    0, 10 phi / eps^2 makes K_p the Carman-Kozeny drag, 180/150 of Ergun's viscous term
    (GidaspowSharp is Ergun exactly below 0.8), plus the isolated-sphere term
    eps^4 (1 + 1.5 sqrt(phi)) / (10 phi) = 0.92 % of it. Reading F as the total force
    (beta = 18 mu eps^2 (1 - eps) F / d^2) would give 0.48 here. At zero slip the law
    is its Stokes part."""
    eps, slip = 0.4, 1e-9  # Re = 2.7e-8: Ergun's inertial term 5e-10 of its viscous one
    ratio = drag_k("Beetstra", [eps], [slip])[(eps, slip)] / drag_k("GidaspowSharp", [eps], [slip])[(eps, slip)]
    phi = 1.0 - eps
    assert ratio == pytest.approx(1.2 * (1.0 + eps**4 * (1.0 + 1.5 * math.sqrt(phi)) / (10.0 * phi)), rel=1e-8, abs=0), ratio
    stokes_part = 3.0 * math.pi * MU_G * D_P * eps * (10.0 * phi / eps**2 + eps**2 * (1.0 + 1.5 * math.sqrt(phi)))
    assert drag_k("Beetstra", [eps], [0.0])[(eps, 0.0)] == pytest.approx(stokes_part, rel=1e-12, abs=0)


def test_beetstra_uses_the_drag_clip_of_the_gidaspow_laws() -> None:
    """eps < 0.2 is evaluated at 0.2 (dragModel::epsMin), as Gidaspow; eps > 1 at 1."""
    k = drag_k("Beetstra", [0.05, 0.2, 1.0, 1.5], [0.5])
    assert k[(0.05, 0.5)] == pytest.approx(k[(0.2, 0.5)], rel=1e-14, abs=0)
    assert k[(0.2, 0.5)] == pytest.approx(beetstra_k(0.2, ref.reynolds(0.2, RHO_G, 0.5, D_P, MU_G)), rel=1e-10, abs=0)
    assert k[(1.5, 0.5)] == pytest.approx(k[(1.0, 0.5)], rel=1e-14, abs=0)
