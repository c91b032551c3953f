"""C++ unit test of the box-grid cell locator: coupling/tests/boxCellLocatorTest builds
cfdDem::boxCellLocator on the mesh of tests/fixtures/box_grid_case (three x blocks of
different cell widths, dyadic coordinates) as the solvers do, serial and decomposed on
2 ranks, and prints the cell of each point. Expected here from the rule of
coupling/README.md (library classes, "Known limits") and the class description: the face
lists are the blockMeshDict's block edges divided evenly; cell i of an axis holds
[x_i, x_i+1) (a point on an interior face belongs to the upper cell, the last cell also
holds its upper face); a point outside the box is clamped per axis to the first or last
cell; the global index is i + n_x (j + n_y k)."""

from __future__ import annotations

import itertools
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from fixtures.built import require_built

from harness.toolchain_env import foam_environment

pytestmark = pytest.mark.toolchain

FIXTURE = Path(__file__).parent / "fixtures" / "box_grid_case"


def _even(lo: float, hi: float, n: int) -> list[float]:
    return [lo + (hi - lo) * i / n for i in range(n + 1)]


# The fixture's blockMeshDict: x blocks [-0.5, 0] / [0, 0.25] / [0.25, 0.75] with 2 / 4 / 2
# cells, y [-0.5, 0.5] 4 cells, z [0, 0.5] 2 cells.
FACES = (
    _even(-0.5, 0.0, 2) + _even(0.0, 0.25, 4)[1:] + _even(0.25, 0.75, 2)[1:],
    _even(-0.5, 0.5, 4),
    _even(0.0, 0.5, 2),
)
N = tuple(len(f) - 1 for f in FACES)
RANK_SPLIT_X = 0.125  # simple (2 1 1) decomposition: the first 4 of the 8 x cells on rank 0


def interval(faces: list[float], s: float) -> int:
    """Cell of coordinate s along one axis: [x_i, x_i+1), last cell closed, clamped outside."""
    n = len(faces) - 1
    if s < faces[1]:
        return 0
    for i in range(1, n):
        if faces[i] <= s < faces[i + 1]:
            return i
    return n - 1


def expected_cell(p: tuple[float, float, float]) -> tuple[int, tuple[float, float, float]]:
    """(global index, centre of the cell) of point p."""
    ijk = [interval(FACES[d], p[d]) for d in range(3)]
    centre = tuple(0.5 * (FACES[d][ijk[d]] + FACES[d][ijk[d] + 1]) for d in range(3))
    return ijk[0] + N[0] * (ijk[1] + N[1] * ijk[2]), centre  # type: ignore[return-value]


def centre_of(ijk: tuple[int, int, int]) -> tuple[float, float, float]:
    return tuple(0.5 * (FACES[d][ijk[d]] + FACES[d][ijk[d] + 1]) for d in range(3))  # type: ignore[return-value]


def probe_points() -> list[tuple[float, float, float]]:
    pts: list[tuple[float, float, float]] = []
    # every cell centre
    pts += [centre_of(ijk) for ijk in itertools.product(*(range(n) for n in N))]
    # every face of every axis: on it, just below, just above (other axes at a cell centre)
    base = centre_of((1, 2, 1))
    for d in range(3):
        for f in FACES[d]:
            for s in (f, f - 1e-9, f + 1e-9):
                p = list(base)
                p[d] = s
                pts.append((p[0], p[1], p[2]))
    # box corners, exactly
    pts += list(itertools.product(*((f[0], f[-1]) for f in FACES)))
    # outside: past each face of the box by 1e-9, 0.1 and 10 m, and outside every corner
    for d in range(3):
        for s in (FACES[d][0] - 1e-9, FACES[d][0] - 0.1, FACES[d][0] - 10.0,
                  FACES[d][-1] + 1e-9, FACES[d][-1] + 0.1, FACES[d][-1] + 10.0):
            p = list(base)
            p[d] = s
            pts.append((p[0], p[1], p[2]))
    pts += list(itertools.product(*((f[0] - 1.0, f[-1] + 1.0) for f in FACES)))
    return pts


def _run(cmd: list[str], cwd: Path, check: bool = True) -> subprocess.CompletedProcess[str]:
    proc = subprocess.run(cmd, cwd=cwd, env=foam_environment(), capture_output=True, text=True, timeout=300)
    if check:
        assert proc.returncode == 0, f"{' '.join(cmd)}:\n{(proc.stdout + proc.stderr)[-3000:]}"
    return proc


def _exe() -> Path:
    return require_built("boxCellLocatorTest")


@pytest.fixture(scope="module")
def box_case(tmp_path_factory: pytest.TempPathFactory) -> Path:
    case = tmp_path_factory.mktemp("locator") / "box"
    shutil.copytree(FIXTURE, case)
    _run(["blockMesh"], case)
    return case


def _points_arg(pts: list[tuple[float, float, float]]) -> str:
    return "(" + " ".join(f"({x!r} {y!r} {z!r})" for x, y, z in pts) + ")"


Lookup = tuple[int, int, tuple[float, float, float]]  # global, local, centre of local


def parse(out: str) -> tuple[dict[int, dict[int, Lookup]], list[str]]:
    """{rank: {point index: lookup}} from the P lines ("[rank] P ..." in parallel) and the
    master's header lines."""
    per_rank: dict[int, dict[int, Lookup]] = {}
    header = []
    for line in out.splitlines():
        m = re.match(r"(?:\[(\d+)\] )?P (\d+) (-?\d+) (-?\d+) (\S+) (\S+) (\S+)$", line)
        if m:
            rank = int(m[1] or 0)
            per_rank.setdefault(rank, {})[int(m[2])] = (
                int(m[3]), int(m[4]), (float(m[5]), float(m[6]), float(m[7])))
        elif line[:2] in ("N ", "F "):
            header.append(line)
    return per_rank, header


def check_header(header: list[str]) -> None:
    assert header[0].split() == ["N", *map(str, N)], header
    for d in range(3):
        fields = header[1 + d].split()
        assert fields[:2] == ["F", str(d)]
        assert [float(v) for v in fields[3:]] == FACES[d], f"axis {d}: {fields[3:]}"
        assert fields[2] == ("0" if d == 0 else "1"), f"uniform flag of axis {d}: {fields[2]}"


def test_points_map_to_the_cell_of_the_rule_serial(box_case: Path) -> None:
    pts = probe_points()
    proc = _run([str(_exe()), "-case", str(box_case), "-points", _points_arg(pts)], box_case)
    per_rank, header = parse(proc.stdout)
    check_header(header)
    found = per_rank[0]
    assert len(found) == len(pts)
    for i, p in enumerate(pts):
        g, local, centre = found[i]
        g_expected, c_expected = expected_cell(p)
        assert g == g_expected, f"point {p}: global cell {g}, expected {g_expected}"
        assert local >= 0 and centre == pytest.approx(c_expected, abs=1e-12), \
            f"point {p}: local cell {local} centred at {centre}, expected {c_expected}"
    # the on-face rule, spelled out for one interior face of each axis
    assert expected_cell((0.0, 0.1, 0.1))[1][0] == 0.03125          # x = 0: the upper (fine) cell
    assert expected_cell((-0.1, -0.25, 0.1))[1][1] == -0.125         # y = -0.25: upper
    assert expected_cell((-0.1, 0.1, 0.5))[1][2] == 0.375            # z = top face: last cell


def test_points_map_to_one_rank_when_decomposed(box_case: Path) -> None:
    pts = probe_points()
    _run(["decomposePar", "-force"], box_case)
    proc = _run(["mpirun", "-np", "2", str(_exe()), "-parallel", "-case", str(box_case),
                 "-points", _points_arg(pts)], box_case)
    per_rank, header = parse(proc.stdout)
    check_header(header)  # the face lists are joined from both ranks' cells
    assert sorted(per_rank) == [0, 1] and all(len(v) == len(pts) for v in per_rank.values())
    for i, p in enumerate(pts):
        g_expected, c_expected = expected_cell(p)
        holders = [r for r in (0, 1) if per_rank[r][i][1] >= 0]
        assert [per_rank[r][i][0] for r in (0, 1)] == [g_expected, g_expected], f"point {p}"
        assert holders == [0 if c_expected[0] < RANK_SPLIT_X else 1], f"point {p}: held by ranks {holders}"
        assert per_rank[holders[0]][i][2] == pytest.approx(c_expected, abs=1e-12), f"point {p}"


def test_mesh_that_is_not_a_box_grid_is_refused(tmp_path: Path) -> None:
    case = tmp_path / "sheared"
    shutil.copytree(FIXTURE, case)
    _run(["blockMesh", "-dict", "system/blockMeshDict.sheared"], case)
    proc = _run([str(_exe()), "-case", str(case), "-points", "((0 0 0.1))"], case, check=False)
    assert proc.returncode != 0
    assert "mesh is not a box grid" in proc.stdout + proc.stderr, (proc.stdout + proc.stderr)[-2000:]
