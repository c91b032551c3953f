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
