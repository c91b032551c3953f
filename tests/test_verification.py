"""Physics verification: each `harness verify` check, asserted to pass.

Checks that need the coupled solver are skipped (with the reason) only while
coupling/platforms/*/bin/cfdDemFoam is not built."""

from __future__ import annotations

from pathlib import Path

import pytest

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
@pytest.mark.timeout(180)
def test_verification_check(check, tmp_path: Path) -> None:
    if check.needs_solver and (reason := _solver_missing_reason()):
        pytest.skip(f"coupled solver not built yet: {reason}")
    results = check.run(tmp_path)
    assert results, f"{check.name} returned no result"
    failed = [f"{r.name}: value {r.value} vs {r.reference} (tol {r.tolerance} {r.tolerance_kind}) {r.detail}"
              for r in results if not r.passed]
    assert not failed, "\n".join(failed)


def test_collision_measurement_detects_wrong_restitution(tmp_path: Path) -> None:
    """The collision measurement is not blind: a contact set for e = 0.8 is
    measured as 0.8 (within 1 %), far from 0.95."""
    from dataclasses import replace

    from harness.verification.collision import MULLER, measure

    m = measure(replace(MULLER, restitution=0.8), wall=False, workdir=tmp_path / "e08")
    assert m.restitution == pytest.approx(0.8, rel=0.01)
    assert abs(m.restitution - 0.95) > 0.1


@pytest.mark.parametrize("module", ["settling", "fluidized_bed", "conservation", "decomposition", "packed_bed"])
def test_verification_run_folders_are_readable(module: str, tmp_path: Path) -> None:
    """Without the solver: the written mesh passes blockMesh + checkMesh and the
    in.liggghts + particles.data run in LIGGGHTS alone with every particle kept
    (frozen bed: not one particle moves)."""
    import importlib
    import re
    import subprocess

    import numpy as np

    from harness.foam import foam_environment
    from harness.verification.liggghts import run_liggghts
    from harness.verification.runfolder import write_run_folder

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
