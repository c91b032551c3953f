"""The toolchain proof: an OpenFOAM application linked to libliggghts runs on
2 MPI ranks, reads a decomposed mesh, lets LIGGGHTS insert particles on the same
communicator, steps both codes, and the per-rank particle counts add up."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from harness.toolchain_env import foam_environment, user_appbin

pytestmark = pytest.mark.toolchain

FIXTURE = Path(__file__).parent / "fixtures" / "hello_case"
N_INSERTED = 64  # 4 x 4 x 4 lattice sites in in.liggghts


def _run(cmd: list[str], cwd: Path, log: str) -> str:
    proc = subprocess.run(
        cmd, cwd=cwd, env=foam_environment(), capture_output=True, text=True, timeout=300
    )
    (cwd / log).write_text(proc.stdout + proc.stderr)
    assert proc.returncode == 0, f"{' '.join(cmd)} failed:\n{(proc.stdout + proc.stderr)[-3000:]}"
    return proc.stdout


def test_hello_coupled_application_on_two_ranks(tmp_path: Path) -> None:
    app = user_appbin() / "liggghtsHelloFoam"
    assert app.is_file(), f"{app} not built: run `make setup`"
    case = tmp_path / "hello"
    shutil.copytree(FIXTURE, case)
    _run(["blockMesh"], case, "log.blockMesh")
    _run(["decomposePar"], case, "log.decomposePar")
    out = _run(["mpirun", "-np", "2", str(app), "-parallel"], case, "log.hello")

    per_rank = {
        int(m["rank"]): (int(m["cells"]), int(m["particles"]))
        for m in re.finditer(
            r"hello: rank (?P<rank>\d+) cells (?P<cells>\d+) particles (?P<particles>\d+)", out
        )
    }
    assert sorted(per_rank) == [0, 1], f"expected a line from each of 2 ranks:\n{out}"
    total = re.search(r"hello: total cells (\d+) particles (\d+) natoms (\d+)", out)
    assert total, out
    cells, particles, natoms = map(int, total.groups())

    assert sum(c for c, _ in per_rank.values()) == cells == 8 * 8 * 4
    assert sum(p for _, p in per_rank.values()) == particles == natoms == N_INSERTED
    # Aligned 2 x 1 x 1 decomposition of a symmetric lattice: each rank holds half.
    assert all(p == N_INSERTED // 2 for _, p in per_rank.values())
    # LIGGGHTS really ran its DEM steps.
    assert "Loop time" in (case / "log.liggghts").read_text()
