"""Verification checks 5 and 6 (issue 3, issue 9) on the coupled solver, on 1 and 2 ranks.

A small box bed (8 x 12 x 6 cells of dx = 1.38 mm, i.e. dx/d_p = 1.15) holds a
lattice of 1.2 mm particles whose outer layers touch every side wall and the floor,
slightly overlapping them (0.04 mm), so that satellite points of the wall particles
fall outside the box and must be moved back into it. The solver writes
monitors/conservation.csv every coupling step. The same bed also runs on a
three-block mesh whose x cells are 1.495/1.38/1.495 mm (the 13/12/13 ratio of the
Link jet mesh): a tensor-product grid, not a uniform one.

check 5: sum over cells of (1 - eps) V_cell = total particle volume to 1e-9 relative,
         and the particle volume = count x pi d^3/6 of the input. Both log columns use
         the same radii: this proves sum_c w_pc = 1 (wall satellites kept) and that each
         satellite is deposited once over the ranks, not where the solid goes (the eps
         test below does that).
check 6: the particle impulse summed per DEM substep by the drag fix against the impulse
         the gas equations received in the step before (assembled drag matrix with the
         solved U, face pressure force), as mean forces, relative to the run's mean
         particle force (harness/verification/conservation.py, coupling/README.md
         "Exchange balance"). Measured at most 3.5e-2, in the first 0.6 ms while the
         lattice settles and the net force changes sign, and its median 2.0e-3;
         tolerances GAP_TOL and GAP_MEDIAN_TOL. Its gas side alone (assembled impulse against the force
         handed to the particles) to GAS_SIDE_TOL.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from fixtures.solver_case import SolverCase, wall_lattice, write_case
from fixtures.solver_run import prepare_and_solve, read_csv, read_internal_scalar_field
from harness.verification.conservation import exchange_force_gap, impulses

pytestmark = pytest.mark.verification

CELLS = (8, 12, 6)
DX = 1.38e-3
D_P = 1.2e-3
WALL_OVERLAP = 0.04e-3
LINK_LIKE_X_BLOCKS = ((3, DX * 13 / 12), (2, DX), (3, DX * 13 / 12))
# check 6 (the gap): measured max 3.5e-2 (np1 = np2, uniform and three-block grid), in
# the first 0.6 ms; 2x margin. Median over the steps 2.0e-3 (2.4e-3 three-block); 4x
# margin. One-sided mutations (coupling/README.md) give medians of 4.5e-2 to 0.59.
GAP_TOL = 7e-2
GAP_MEDIAN_TOL = 1e-2
# its gas side alone: measured 5e-15 on the uniform mesh (face and cell eps sums equal),
# 1.3e-3 on the three-block grid (they are not); gas-side mutations give 8.7e-2 and more
GAS_SIDE_TOL = {"uniform": 1e-8, "xblocks": 5e-3}


def _case(np_: int, x_blocks: tuple[tuple[int, float], ...] | None = None) -> SolverCase:
    lx = sum(n * w for n, w in x_blocks) if x_blocks else None
    positions = wall_lattice(CELLS, DX, D_P, layers=4, wall_gap=WALL_OVERLAP, lx=lx)
    grid = {1: (1, 1, 1), 2: (2, 1, 1)}[np_]
    return SolverCase(cells=CELLS, dx=DX, positions=positions, diameter=D_P, u_superficial=0.3,
                      end_time=0.002, write_interval=0.001, decomposition=grid, x_blocks=x_blocks)


@pytest.fixture(scope="module", params=[(1, None), (2, None), (1, LINK_LIKE_X_BLOCKS), (2, LINK_LIKE_X_BLOCKS)],
                ids=["np1", "np2", "np1_xblocks", "np2_xblocks"])
def conservation_run(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, SolverCase]:
    np_, x_blocks = request.param
    case = _case(np_, x_blocks)
    name = f"conservation_np{np_}" + ("_xblocks" if x_blocks else "")
    folder = write_case(tmp_path_factory.mktemp(name) / "run", case)
    prepare_and_solve(folder, np_)
    return folder, case


def test_xblocks_mesh_is_a_non_uniform_tensor_grid(conservation_run: tuple[Path, SolverCase]) -> None:
    """The locator sees the blocks' widths (and the uniform case as uniform)."""
    folder, case = conservation_run
    log = (folder / "log.cfdDemFoam").read_text()
    m = re.search(r"^boxCellLocator: \((\d+) (\d+) (\d+)\) cells .* widths x \[(\S+), (\S+)\]", log, re.M)
    assert m, "no locator summary in the solver log"
    assert tuple(int(v) for v in m.groups()[:3]) == CELLS
    widths = sorted({w for _, w in case.x_blocks} if case.x_blocks else {DX})
    assert float(m.group(4)) == pytest.approx(widths[0], rel=1e-5)
    assert float(m.group(5)) == pytest.approx(widths[-1], rel=1e-5)


def test_fixture_particles_cross_walls() -> None:
    """The bed really tests wall handling: at dx/d_p = 1.15, outer particles overlap the walls."""
    case = _case(1)
    r = D_P / 2
    Lx, _, Lz = case.box
    p = case.positions
    assert DX / D_P == pytest.approx(1.15)
    assert np.isclose(p[:, 0].min(), r - WALL_OVERLAP) and np.isclose(p[:, 0].max(), Lx - r + WALL_OVERLAP)
    assert np.isclose(p[:, 2].min(), r - WALL_OVERLAP) and np.isclose(p[:, 2].max(), Lz - r + WALL_OVERLAP)
    assert np.isclose(p[:, 1].min(), r - WALL_OVERLAP)
    # outermost satellite shell of the divided model: r (5/6)^(1/3) > r - overlap
    assert r * (2.5 / 3) ** (1 / 3) > r - WALL_OVERLAP


def test_check5_volume_conservation(conservation_run: tuple[Path, SolverCase]) -> None:
    folder, case = conservation_run
    header, rows = read_csv(folder / "monitors/conservation.csv")
    assert header[:3] == ["time", "particle_volume", "solid_volume_in_cells"]
    assert len(rows) >= 15, "expected one row per coupling step"
    expected = len(case.positions) * math.pi / 6 * D_P**3
    for t, particle_volume, solid_in_cells, *_ in rows:
        assert particle_volume == pytest.approx(expected, rel=1e-12), t
        assert abs(solid_in_cells - particle_volume) <= 1e-9 * particle_volume, (
            f"t = {t}: solid volume in cells {solid_in_cells!r} vs particles {particle_volume!r}")


def test_deposition_is_smooth_at_dx_over_dp_1_15(conservation_run: tuple[Path, SolverCase]) -> None:
    """No cell lumps particles: a lumping scheme at dx/d_p = 1.15 gives cells with eps near
    0 (or below) next to empty ones; spreading keeps every cell well above random close
    packing's 0.36 here (lattice bed, solid fraction about 0.4)."""
    folder, _ = conservation_run
    eps_files = sorted(folder.glob("processor*/0.001/voidfraction")) or [folder / "0.001/voidfraction"]
    eps = np.concatenate([read_internal_scalar_field(f) for f in eps_files])
    assert eps.size == math.prod(CELLS)
    bed = eps[eps < 0.999]
    assert bed.size > 0
    assert bed.min() > 0.45, f"min voidfraction {bed.min()}"


@pytest.mark.timeout(900)
def test_check6_momentum_exchange(conservation_run: tuple[Path, SolverCase]) -> None:
    folder, _ = conservation_run
    log = pd.read_csv(folder / "monitors/conservation.csv")
    assert list(log.columns[3:]) == [
        "fluid_force_x", "fluid_force_y", "fluid_force_z",
        "particle_impulse_x", "particle_impulse_y", "particle_impulse_z",
        "gas_impulse_x", "gas_impulse_y", "gas_impulse_z"]
    time, particle_impulse, gas_impulse = impulses(log)
    assert (np.linalg.norm(particle_impulse[1:], axis=1) > 0).all(), "no fluid impulse on the particles"
    gap = exchange_force_gap(time, particle_impulse, gas_impulse)
    worst = int(gap.argmax())
    assert gap.max() <= GAP_TOL, (
        f"t = {time[worst + 2]}: |F_p(n+1) + F_g(n)| / mean|F_p| = {gap.max():.3e} > {GAP_TOL} "
        f"(median {np.median(gap):.2e})")
    # the max bounds the settling transient, the median the steps after it
    assert np.median(gap) <= GAP_MEDIAN_TOL, f"median gap {np.median(gap):.3e} > {GAP_MEDIAN_TOL}"


@pytest.mark.timeout(900)
def test_check6_gap_is_the_substep_drag(conservation_run: tuple[Path, SolverCase]) -> None:
    """Split of the check-6 gap, pairs as there. Gas side: the impulse assembled in step n
    against the force the particles were handed at its end (same K_p, u_p, v_p(t_n); the
    pressure parts differ only by face vs cell eps, which cancels in the domain sum on a
    uniform mesh with linear interpolation, not on the three-block grid). Particle side: the substep sum of step n + 1
    against that handed force, the frozen vs per-substep drag, which carries the gap."""
    folder, case = conservation_run
    log = pd.read_csv(folder / "monitors/conservation.csv")
    time, particle_impulse, gas_impulse = impulses(log)
    step = np.diff(time)[:, None]
    handed = log[["fluid_force_x", "fluid_force_y", "fluid_force_z"]].to_numpy()[1:-1]
    particle = (particle_impulse[1:] / step)[1:]
    gas = (gas_impulse[1:] / step)[:-1]
    scale = np.linalg.norm(particle_impulse[1:] / step, axis=1).mean()
    gas_side = np.linalg.norm(gas + handed, axis=1) / scale
    substeps = np.linalg.norm(particle - handed, axis=1) / scale
    tol = GAS_SIDE_TOL["xblocks" if case.x_blocks else "uniform"]
    assert gas_side.max() <= tol, f"|F_g(n) + F(n)| / mean|F_p| = {gas_side.max():.3e} > {tol}"
    assert substeps.max() <= GAP_TOL, f"|F_p(n+1) - F(n)| / mean|F_p| = {substeps.max():.3e}"
