"""C++ unit test of the drag laws: coupling/tests/dragModelTest constructs each law
through dragModel::New (as the solvers do from couplingProperties) and prints K_p for
given eps and slip; compared here with the Gidaspow formulas of
harness/verification/references.py (coupling/README.md, "Drag"), an independent
Python evaluation: K_p = beta V_p / (1 - eps)."""

from __future__ import annotations

import math
import subprocess

import pytest

from harness.toolchain_env import foam_environment, user_appbin
from harness.verification import references as ref

pytestmark = pytest.mark.toolchain

RHO_G, MU_G, D_P = 1.2, 1.8e-5, 1e-3
EPS = (0.6, 0.79, 0.8, 0.81, 0.95)
# Re = eps rho slip d / mu from 2.7 to 1270: both Wen-Yu Cd branches (Re = 1000)
SLIPS = (0.05, 0.5, 5.0, 20.0)


def drag_k(model: str, eps: list[float], slips: list[float], d: float = D_P) -> dict[tuple[float, float], float]:
    exe = user_appbin() / "dragModelTest"
    if not exe.is_file():
        pytest.skip(f"{exe} not built (coupling/Allwmake)")
    cmd = [str(exe), "-dragModel", model, "-rho", repr(RHO_G), "-mu", repr(MU_G), "-d", repr(d),
           "-eps", "(" + " ".join(repr(e) for e in eps) + ")", "-slip", "(" + " ".join(repr(s) for s in slips) + ")"]
    proc = subprocess.run(cmd, env=foam_environment(), capture_output=True, text=True, timeout=60)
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
        assert value == pytest.approx(expected, rel=1e-10), f"{model} eps {eps} slip {slip}: {value} vs {expected}"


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
    assert k[(0.05, 0.5)] == pytest.approx(k[(0.2, 0.5)], rel=1e-14)
    assert k[(0.2, 0.5)] == pytest.approx(k_formula(0.2, 0.5, True), rel=1e-10)


def test_lone_particle_is_stokes_drag() -> None:
    """eps = 1, slip -> 0: K_p -> 3 pi mu d, times the blend's Wen-Yu weight
    phi(1) = arctan(52.5)/pi + 0.5 plus (1 - phi) of Ergun's inertial term (-> 0)."""
    k = drag_k("GidaspowBlended", [1.0], [1e-9])[(1.0, 1e-9)]
    phi = math.atan(262.5 * 0.2) / math.pi + 0.5
    assert k == pytest.approx(phi * 3 * math.pi * MU_G * D_P, rel=1e-6)


def test_unknown_drag_model_names_the_valid_ones() -> None:
    exe = user_appbin() / "dragModelTest"
    if not exe.is_file():
        pytest.skip(f"{exe} not built (coupling/Allwmake)")
    proc = subprocess.run([str(exe), "-dragModel", "Gidaspow", "-rho", "1.2", "-mu", "1.8e-5", "-d", "1e-3",
                           "-eps", "(0.5)", "-slip", "(0.1)"], env=foam_environment(), capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode != 0
    out = proc.stdout + proc.stderr
    assert "Unknown dragModel Gidaspow" in out and "GidaspowBlended" in out and "GidaspowSharp" in out, out[-2000:]
