"""C++ unit test of the deposition weights: coupling/tests/depositionTest starts LIGGGHTS
on particles placed by this test in the mesh of tests/fixtures/box_grid_case, selects the
`divided` kernel through voidFractionModel::New, builds particleCellWeights for owned and
ghost particles and deposits the particle volumes (as momentumExchange::depositVolume),
serial and on 2 ranks. Expected here (coupling/README.md, "Deposition"):

- the shares w_pc of a particle sum to 1 over all cells of all ranks, wall-overlapping
  particles included (satellites beyond a wall go to the nearest inside cell);
- a sphere inside one cell puts its whole volume there;
- a sphere whose centre lies at signed distance h from a face (h > 0: centre above the
  face) puts into the upper cell the volume fraction of the sphere above the plane,
  1 - cap(r + h) with the spherical cap V_cap(a) = pi a^2 (3 r - a)/3 of height a = r - h
  (Archimedes), i.e. f(h) = (r + h)^2 (2 r - h) / (4 r^3); the satellite kernel resolves
  it to within its quadrature error (below);
- the deposited volume sum_c w_pc V_p per cell adds up to sum_p V_p (check 5 of
  harness/verification).
"""

from __future__ import annotations

import math
import re
import shutil
import subprocess
from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest

from fixtures.built import require_built

from harness.toolchain_env import foam_environment, user_appbin

pytestmark = pytest.mark.toolchain

FIXTURE = Path(__file__).parent / "fixtures" / "box_grid_case"
BOX = ((-0.5, 0.75), (-0.5, 0.5), (0.0, 0.5))  # the fixture's blockMeshDict
R = 0.1  # particle radius: coarse cells are 0.25 wide, the x block [0, 0.25] has 0.0625
H_OVER_R = (-0.95, -0.8, -0.5, -0.2, 0.0, 0.3, 0.6, 0.9)
RANK_SPLIT_X = 0.125  # simple (2 1 1) and LIGGGHTS processors 2 1 1 both split there

# Quadrature error of the satellite kernel for a cap share: each satellite stands for
# 1/(nRadial nAngular) of the volume, and the points of a shell resolve the zone of their
# sphere beyond a plane (area proportional to its height, Archimedes) to a few points;
# the volume-median shell radii add a radial error of < 0.01 for 3 shells. Default 3 x 20:
# 4 satellites of 60 (the worst of the 35 cases here is 3.1, at h = 0.3 r across a z face);
# 10 x 200: 0.01 (worst here 0.007).
CAP_TOLERANCE = {(3, 20): 4 / 60, (10, 200): 0.01}


def upper_share(h: float, r: float = R) -> float:
    """Volume fraction of a sphere above a plane at distance h below its centre (h > 0:
    centre above the plane), from the spherical cap (Archimedes)."""
    h = max(-r, min(r, h))
    return (r + h) ** 2 * (2 * r - h) / (4 * r**3)


def sphere_volume(r: float) -> float:
    return 4.0 / 3.0 * math.pi * r**3


@dataclass(frozen=True)
class Particle:
    centre: tuple[float, float, float]
    radius: float = R
    # the face it straddles: (axis, coordinate), None if inside one cell
    face: tuple[int, float] | None = None
    h: float = 0.0
    cell: tuple[float, float, float] | None = None  # centre of its one cell (face None)


def particles() -> list[Particle]:
    ps = [Particle((-0.375, -0.375, 0.125), cell=(-0.375, -0.375, 0.125)),  # inside one coarse cell
          Particle((0.625, 0.375, 0.375), radius=0.12, cell=(0.625, 0.375, 0.375)),  # 0.005 from its faces
          Particle((-0.47, -0.47, 0.03), cell=(-0.375, -0.375, 0.125))]  # over three walls: corner cell
    # straddling x = -0.25, y = -0.25 and z = 0.25 between coarse cells
    for axis, centre in ((0, (-0.25, -0.375, 0.125)), (1, (-0.375, -0.25, 0.125)), (2, (-0.375, -0.375, 0.25))):
        for q in H_OVER_R:
            c = list(centre)
            c[axis] += q * R
            ps.append(Particle((c[0], c[1], c[2]), face=(axis, centre[axis]), h=q * R))
    # overlapping the wall x = -0.5 and straddling y = -0.25: the wall does not move volume
    # across y (satellites are clamped in x only)
    for q in (-0.5, 0.0, 0.5):
        ps.append(Particle((-0.45, -0.25 + q * R, 0.375), face=(1, -0.25), h=q * R))
    # straddling the ranks' boundary x = 0.125 in the fine x block (cells of 0.0625)
    for q in H_OVER_R:
        ps.append(Particle((RANK_SPLIT_X + q * R, 0.125, 0.375), face=(0, RANK_SPLIT_X), h=q * R))
    return ps


def write_particles(case: Path, ps: list[Particle]) -> None:
    """particles.data for read_data, atom_style granular: id type diameter density x y z."""
    lines = ["LIGGGHTS data file of tests/test_deposition.py", "", f"{len(ps)} atoms", "1 atom types",
             *(f"{lo!r} {hi!r} {a}lo {a}hi" for (lo, hi), a in zip(BOX, "xyz")), "", "Atoms", ""]
    lines += [f"{i + 1} 1 {2 * p.radius!r} 2500 {p.centre[0]!r} {p.centre[1]!r} {p.centre[2]!r}"
              for i, p in enumerate(ps)]
    (case / "particles.data").write_text("\n".join(lines) + "\n")


def _run(cmd: list[str], cwd: Path) -> str:
    proc = subprocess.run(cmd, cwd=cwd, env=foam_environment(), capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, f"{' '.join(cmd)}:\n{(proc.stdout + proc.stderr)[-3000:]}"
    return proc.stdout


@pytest.fixture(scope="module")
def case(tmp_path_factory: pytest.TempPathFactory) -> Path:
    require_built("depositionTest")
    folder = tmp_path_factory.mktemp("deposition") / "box"
    shutil.copytree(FIXTURE, folder)
    write_particles(folder, particles())
    _run(["blockMesh"], folder)
    _run(["decomposePar", "-force"], folder)
    return folder


@dataclass
class Deposition:
    # particle id -> [(rank, owned, cell centre, share)]
    shares: dict[int, list[tuple[int, bool, tuple[float, float, float], float]]]
    # (rank, cell centre) -> (deposited volume, cell volume)
    cells: dict[tuple[int, tuple[float, float, float]], tuple[float, float]]
    # rank -> (owned particle volume, deposited volume)
    totals: dict[int, tuple[float, float]]


def deposit(case: Path, ranks: int, kernel: tuple[int, int] | None = None) -> Deposition:
    cmd = [str(user_appbin() / "depositionTest"), "-case", str(case)]
    if kernel:
        cmd += ["-nRadial", str(kernel[0]), "-nAngular", str(kernel[1])]
    if ranks > 1:
        cmd = ["mpirun", "-np", str(ranks), *cmd, "-parallel"]
    out = _run(cmd, case)
    result = Deposition(defaultdict(list), {}, {})
    for line in out.splitlines():
        m = re.match(r"(?:\[(\d+)\] )?([WVT]) (.*)$", line)
        if not m:
            continue
        rank, kind, f = int(m[1] or 0), m[2], m[3].split()
        if kind == "W":
            result.shares[int(f[0])].append((rank, f[1] == "1", (float(f[2]), float(f[3]), float(f[4])), float(f[5])))
        elif kind == "V":
            result.cells[(rank, (float(f[0]), float(f[1]), float(f[2])))] = (float(f[3]), float(f[4]))
        else:
            result.totals[rank] = (float(f[0]), float(f[1]))
    assert sorted(result.totals) == list(range(ranks)), out[-3000:]
    return result


def check_deposition(dep: Deposition, ps: list[Particle], kernel: tuple[int, int], ranks: int) -> list[float]:
    """All checks of the module docstring; returns the cap-share errors."""
    errors = []
    for i, p in enumerate(ps):
        rows = dep.shares[i + 1]
        owners = {rank for rank, owned, _, _ in rows if owned}
        assert len(owners) == 1, f"particle {p}: owned on ranks {owners}"
        total = sum(s for *_, s in rows)
        assert total == pytest.approx(1.0, abs=1e-12), f"particle {p}: shares sum to {total}"
        if p.face is None:
            # inside one cell (or the corner cell, the rest beyond the walls): that cell only
            assert len(rows) == 1 and rows[0][3] == pytest.approx(1.0, abs=1e-12), f"particle {p}: {rows}"
            assert rows[0][2] == pytest.approx(p.cell, abs=1e-12), f"particle {p}: {rows}"
            continue
        axis, face = p.face
        upper = sum(s for _, _, c, s in rows if c[axis] > face)
        errors.append(upper - upper_share(p.h))
        assert abs(upper - upper_share(p.h)) <= CAP_TOLERANCE[kernel], \
            f"kernel {kernel}, particle {p}: upper share {upper:.4f}, cap formula {upper_share(p.h):.4f}"
        if axis == 0 and face == RANK_SPLIT_X and ranks == 2:
            # the upper side is rank 1's: its share comes from rank 1's owned or ghost copy
            assert upper == pytest.approx(sum(s for rank, _, _, s in rows if rank == 1), abs=1e-12)
    # deposition through the same matrix: cell volume = sum of share x V_p in that cell
    per_cell: dict[tuple[int, tuple[float, float, float]], float] = defaultdict(float)
    for i, p in enumerate(ps):
        for rank, _, c, s in dep.shares[i + 1]:
            per_cell[(rank, c)] += s * sphere_volume(p.radius)
    assert set(per_cell) == set(dep.cells)
    for key, (solid, _) in dep.cells.items():
        assert solid == pytest.approx(per_cell[key], rel=1e-12), f"cell {key}"
    # conservation: deposited = particle volume, over all ranks
    particle_volume = sum(sphere_volume(p.radius) for p in ps)
    owned = sum(v for v, _ in dep.totals.values())
    deposited = sum(d for _, d in dep.totals.values())
    assert owned == pytest.approx(particle_volume, rel=1e-14)
    # round-off of adding up to 2000 equal shares: ~1e-14 relative
    assert abs(deposited - particle_volume) <= 1e-12 * particle_volume, f"{deposited} vs {particle_volume}"
    return errors


@pytest.fixture(scope="module")
def depositions(case: Path) -> Callable[[int, tuple[int, int]], Deposition]:
    """One program run per (ranks, kernel), shared by the tests (each run starts OpenFOAM
    and LIGGGHTS)."""
    cache: dict[tuple[int, tuple[int, int]], Deposition] = {}

    def get(ranks: int, kernel: tuple[int, int]) -> Deposition:
        if (ranks, kernel) not in cache:
            cache[(ranks, kernel)] = deposit(case, ranks, kernel if kernel != (3, 20) else None)
        return cache[(ranks, kernel)]

    return get


@pytest.mark.parametrize("kernel", [(3, 20), (10, 200)])
@pytest.mark.parametrize("ranks", [1, 2])
def test_shares_sum_to_one_conserve_volume_and_split_as_the_cap_formula(
        depositions: Callable[[int, tuple[int, int]], Deposition], ranks: int, kernel: tuple[int, int]) -> None:
    """(3, 20) is run without dividedCoeffs: the defaults."""
    errors = check_deposition(depositions(ranks, kernel), particles(), kernel, ranks)
    assert len(errors) == 35


def test_finer_kernel_is_closer_to_the_cap_formula(depositions: Callable[[int, tuple[int, int]], Deposition]) -> None:
    """The RMS cap-share error falls with more satellites (the quadrature converges)."""
    rms = {}
    for kernel in ((3, 20), (10, 200)):
        errors = check_deposition(depositions(1, kernel), particles(), kernel, 1)
        rms[kernel] = math.sqrt(sum(e * e for e in errors) / len(errors))
    assert rms[(10, 200)] < 0.5 * rms[(3, 20)], rms
