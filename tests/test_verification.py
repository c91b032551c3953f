"""Physics verification: each `harness verify` check, asserted to pass.

Checks that need the coupled solver are skipped (with the reason) only while
coupling/platforms/*/bin/cfdDemFoam is not built."""

from __future__ import annotations

from pathlib import Path

import pytest

from fixtures.built import HOW

from harness.verification.registry import all_checks
from harness.verification.solver import SolverMissing, solver_path

pytestmark = [pytest.mark.verification, pytest.mark.toolchain]


def _solver_missing_reason() -> str | None:
    try:
        solver_path()
    except SolverMissing as err:
        return str(err)
    return None


@pytest.mark.parametrize("check", all_checks(), ids=lambda c: c.name)
@pytest.mark.timeout(600)  # a hang guard: a loaded 2-core machine runs a check for minutes
def test_verification_check(check, tmp_path: Path) -> None:
    if check.needs_solver and (reason := _solver_missing_reason()):
        pytest.fail(f"coupled solver not built: {reason}: {HOW}", pytrace=False)
    results = check.run(tmp_path)
    assert results, f"{check.name} returned no result"
    failed = [f"{r.name}: value {r.value} vs {r.reference} (tol {r.tolerance} {r.tolerance_kind}) {r.detail}"
              for r in results if not r.passed]
    assert not failed, "\n".join(failed)


@pytest.mark.timeout(120)
def test_collision_measurement_detects_wrong_restitution(tmp_path: Path) -> None:
    """The collision measurement is not blind: a contact set for e = 0.8 is
    measured as 0.8 (within 1 %), far from 0.95."""
    from dataclasses import replace

    from harness.verification.collision import Impact, case_from_spec, measure

    muller = case_from_spec("muller")
    m = measure(replace(muller, restitution_pp=0.8), Impact(wall=False, v_n=1.0), workdir=tmp_path / "e08")
    assert m.restitution == pytest.approx(0.8, rel=0.01)
    assert abs(m.restitution - 0.95) > 0.1


def test_collision_duration_reference_is_the_spec_input() -> None:
    """The pair's reference duration is the spec's collision_time itself (not
    recomputed from k_n); the wall's is eq. 2 rescaled to m_eff = m_p: sqrt(2) tau
    for e_pw = e_pp."""
    import math

    from harness.spec.loader import load_spec
    from harness.spec.case_spec import spec_path
    from harness.verification.collision import case_from_spec, reference_duration

    muller = case_from_spec("muller")
    assert reference_duration(muller, wall=False) == load_spec(spec_path("muller")).contact.collision_time
    assert reference_duration(muller, wall=True) == pytest.approx(math.sqrt(2.0) * 1e-4, rel=1e-12)


@pytest.mark.timeout(120)
def test_oblique_measurement_detects_halved_friction(tmp_path: Path) -> None:
    """The oblique check is not blind: a wall contact with mu halved (0.05) gives half
    the Coulomb impulse (within 2 %) and fails the check against Muller's mu = 0.1."""
    from dataclasses import replace

    from harness.verification.collision import (
        OBLIQUE_TOL, Impact, case_from_spec, measure, reference_spin, reference_tangential_change,
    )

    muller = case_from_spec("muller")
    halved = replace(muller, friction_pw=0.5 * muller.friction_pw)
    impact = Impact(wall=True, v_n=0.5, v_t=2.5)
    m = measure(halved, impact, workdir=tmp_path / "mu005")
    assert m.tangential_change == pytest.approx(reference_tangential_change(halved, impact), rel=OBLIQUE_TOL)
    assert m.spin == pytest.approx(reference_spin(halved, impact)[0], rel=OBLIQUE_TOL)
    assert abs(m.tangential_change / reference_tangential_change(muller, impact) - 1) > 0.4


def test_oblique_reference_refuses_a_sticking_impact() -> None:
    """Below v_t = (7/2) mu (1+e) v_n the slip stops inside the contact: the Coulomb
    impulse mu (1+e) v_n is not the answer, and the reference says so."""
    from harness.verification.collision import Impact, case_from_spec, reference_tangential_change, sliding_margin

    muller = case_from_spec("muller")
    sticking = Impact(wall=True, v_n=0.5, v_t=0.3)  # margin 0.3 / 0.34 < 1
    assert sliding_margin(muller, sticking) < 1.0
    with pytest.raises(ValueError, match="not gross sliding"):
        reference_tangential_change(muller, sticking)


@pytest.mark.parametrize("module", ["settling", "fluidized_bed", "conservation", "decomposition", "packed_bed",
                                    "packed_bed_blended"])
def test_verification_run_folders_are_readable(module: str, tmp_path: Path) -> None:
    """Without the solver: the written mesh passes blockMesh + checkMesh and the
    in.liggghts + particles.data run in LIGGGHTS alone with every particle kept
    (frozen bed: not one particle moves)."""
    import importlib
    import re
    import subprocess

    import numpy as np

    from harness.toolchain_env import foam_environment
    from harness.verification.liggghts import run_liggghts
    from harness.verification.verification_case import write_run_folder

    built = importlib.import_module(f"harness.verification.{module}").build_case()
    case = built[0] if isinstance(built, tuple) else built
    folder = write_run_folder(tmp_path / module, case, module)
    env = foam_environment()
    for cmd in (["blockMesh"], ["checkMesh"]):
        proc = subprocess.run(cmd, cwd=folder, env=env, capture_output=True, text=True, timeout=120)
        assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    assert "Mesh OK" in proc.stdout
    cells = int(re.search(r"cells:\s+(\d+)", proc.stdout).group(1))
    assert cells == case.box.nx * case.box.ny * case.box.nz

    script = folder / "in.check"
    script.write_text(
        "variable px index 1\nvariable py index 1\nvariable pz index 1\nvariable restart index none\nvariable restarted index 0\n"
        + (folder / "in.liggghts").read_text()
        + "variable n equal count(all)\nvariable ymax equal bound(all,ymax)\n"
        + "run 200\nprint \"CHECK ${n} ${ymax}\"\n"
    )
    log = run_liggghts(script, folder, timeout_s=120)
    n, ymax = re.search(r"^CHECK (\S+) (\S+)", log, re.M).groups()
    assert int(n) == len(case.positions)
    if case.frozen:
        assert float(ymax) == pytest.approx(float(np.max(case.positions[:, 1])), rel=1e-9)  # particles.data has 10 digits


def test_blended_drag_design_tells_the_blend_from_either_branch() -> None:
    """The zones of packed_bed_blended are where the blend is neither branch: at every
    zone and velocity the sharp law (GidaspowSharp) is more than 2.5 tolerances from the
    blended reference, and at eps 0.80 both Ergun and Wen-Yu are more than 10; the
    lattice diameters give the design eps (eps = 1 - 8 (pi/6) (d/dx)^3)."""
    import math

    from harness.verification import packed_bed_blended as blended
    from harness.verification import references as ref

    rho, mu = 1.2, 1.8e-5
    for eps in blended.ZONE_EPS:
        d = blended.lattice_diameter(eps)
        assert 1 - 8 * math.pi / 6 * (d / blended.CELL) ** 3 == pytest.approx(eps, abs=1e-12)
        for u in blended.VELOCITIES:
            reference = blended.blended_pressure_gradient(u, eps, d, rho, mu)
            assert reference == pytest.approx(  # Ergun's form: the branch check 3 reads
                ref.ergun_pressure_gradient(u, eps, d, rho, mu), rel=0.03 if eps < 0.8 else 0.3)
            sharp = ref.gidaspow_beta(eps, u / eps, d, rho, mu, blended=False) * u / eps**2
            assert abs(sharp / reference - 1) > 2.5 * blended.TOL
            if eps == 0.80:
                for beta in (ref.ergun_beta, ref.wen_yu_beta):
                    assert abs(beta(eps, u / eps, d, rho, mu) * u / eps**2 / reference - 1) > 10 * blended.TOL


@pytest.mark.timeout(600)
def test_blended_drag_check_fails_on_the_sharp_law(tmp_path: Path) -> None:
    """packed_bed_blended is not blind to the law: the same bed run with GidaspowSharp
    fails every result (measured: +1.4/+2.7 % at eps 0.79, -6.2/-13 % at 0.80,
    -1.4/-3.3 % at 0.81, U 0.3/0.6 m/s)."""
    from harness.verification.packed_bed_blended import check_packed_bed_blended

    if reason := _solver_missing_reason():
        pytest.fail(f"coupled solver not built: {reason}: {HOW}", pytrace=False)
    results = check_packed_bed_blended(tmp_path, drag_model="GidaspowSharp")
    assert len(results) == 6
    passed = [f"{r.name}: {r.value} vs {r.reference}" for r in results if r.passed]
    assert not passed, "\n".join(passed)


def test_heating_reference_follows_gunn_at_the_slip() -> None:
    """The falling bead's heating rate h pi d^2 / (m c_p), h = Nu k / d, from Gunn at
    Re = eps rho w d / mu: hand evaluation at eps 1, where Nu = 2 (1 + 0.7 Re^0.2
    Pr^1/3) + 0.13 Re^0.7 Pr^1/3."""
    import math

    from harness.verification import settling

    s = settling.ideal_gas_setup()
    w, rho, mu = 0.2, 0.38, 1.8e-5
    re = rho * w * settling.DIAMETER / mu
    pr3 = (s.cp_gas * mu / s.kappa) ** (1 / 3)
    nu = 2 * (1 + 0.7 * re**0.2 * pr3) + 0.13 * re**0.7 * pr3
    mass = settling.DENSITY * math.pi / 6 * settling.DIAMETER**3
    rate = nu * s.kappa / settling.DIAMETER * math.pi * settling.DIAMETER**2 / (mass * s.cp_particle)
    got, got_nu = settling.heating_rate_reference(w, 1.0, rho, mu)
    assert got_nu == pytest.approx(nu, rel=1e-12) and got == pytest.approx(rate, rel=1e-12)
    # a bead at rest is heated more slowly (Nu 2 at Re 0)
    assert settling.heating_rate_reference(0.0, 1.0, rho, mu)[1] == pytest.approx(2.0)
