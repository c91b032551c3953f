"""Pressure drop of a frozen packed bed at the inlet (the check-4 deficit, issue 3).

A fixed bed fills the bottom three layers of a 6 x 12 x 3 box of 2 mm cells, one
particle at each cell centre, so every bed cell has the same eps = 0.887 (Wen-Yu
branch of Gidaspow); gas at 0.3 m/s. Model A's gas momentum in a fixed bed is
-eps grad p = beta u, so between the inlet face and the first cell centre (half a
cell) the pressure falls by beta u / eps dy/2, and each cell carries eps u = U_sup. With the inlet's HbyA set to U_b (plain fixedFluxPressure
behaviour) that half cell had no pressure drop and the first layer half its gas
velocity, drag and pressure-gradient force: the fluidized-bed check read 11 % low.
Also the whole-domain balance A (p_in - rho_g g L_y) = F_y - rho_g g V_s (F_y the
fluid force on the particles, from the conservation log), to 0.5 %. Gas walls are
slip: with no-slip walls the wall shear on the gas is a further term of the balance.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from fixtures.solver_case import SolverCase, patch_average, write_case
from fixtures.solver_run import prepare_and_solve, read_csv, read_internal_scalar_field

pytestmark = pytest.mark.verification

CELLS = (6, 12, 3)
DX = 2e-3
D_P = 1.2e-3
U_SUP = 0.3
RHO_G, MU_G, G = 1.2, 1.8e-5, 9.81
END = 0.03


def wen_yu_gradient(u_sup: float, eps: float) -> float:
    """-dp/dy = beta u / eps of a fixed bed, beta of Wen & Yu (1966) as in Gidaspow
    (1994), u = u_sup / eps the interstitial velocity, Pa/m."""
    u = u_sup / eps
    re = eps * RHO_G * u * D_P / MU_G
    cd = 24 / re * (1 + 0.15 * re**0.687)
    beta = 0.75 * cd * eps * (1 - eps) * RHO_G * u * eps**-2.65 / D_P
    return beta * u / eps


def _case() -> SolverCase:
    xs = DX * (np.arange(CELLS[0]) + 0.5)
    zs = DX * (np.arange(CELLS[2]) + 0.5)
    ys = DX * (np.arange(3) + 0.5)
    pos = np.array([(x, y, z) for y in ys for z in zs for x in xs])
    return SolverCase(cells=CELLS, dx=DX, positions=pos, diameter=D_P, u_superficial=U_SUP, end_time=END,
                      write_interval=END, max_delta_t=5e-4, frozen=True, gas_slip_walls=True,
                      function_objects=patch_average("inletPressure", "p", "inlet"))


@pytest.fixture(scope="module")
def frozen_bed(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, SolverCase]:
    case = _case()
    folder = write_case(tmp_path_factory.mktemp("frozen_bed") / "run", case)
    prepare_and_solve(folder, 1)
    return folder, case


def _layers(folder: Path, name: str) -> np.ndarray:
    values = np.array(read_internal_scalar_field(folder / f"{END:g}" / name))
    return values.reshape(CELLS[2], CELLS[1], CELLS[0]).mean(axis=(0, 2))


def _inlet_pressure(folder: Path) -> float:
    f = next((folder / "postProcessing/inletPressure").glob("*/surfaceFieldValue.dat"))
    rows = [line.split() for line in f.read_text().splitlines() if line.strip() and not line.startswith("#")]
    return float(rows[-1][1])


def _layer_flux(folder: Path) -> np.ndarray:
    """Layer means of eps u_y at the cell centres."""
    text = (folder / f"{END:g}" / "U").read_text()
    body = text[text.index("internalField"):]
    n = math.prod(CELLS)
    values = np.array(re.sub(r"[()]", " ", body[body.index("(") + 1:]).split()[:3 * n], dtype=float)
    uy = values.reshape(CELLS[2], CELLS[1], CELLS[0], 3)[..., 1]
    eps = np.array(read_internal_scalar_field(folder / f"{END:g}" / "voidfraction")).reshape(uy.shape)
    return (eps * uy).mean(axis=(0, 2))


def test_inlet_half_cell_carries_its_pressure_drop(frozen_bed: tuple[Path, SolverCase]) -> None:
    """The half cell next to the inlet falls like the bed interior: about half the drop
    of the first interior face (before the fix: zero). Measured 1.2x half of it; the
    whole bed is within 10 % of Wen-Yu (bed-top cell included)."""
    folder, case = frozen_bed
    eps = _layers(folder, "voidfraction")
    assert eps[:3] == pytest.approx(1 - math.pi / 6 * D_P**3 / DX**3, rel=1e-9), eps[:4]
    assert eps[3] == pytest.approx(1.0)
    dynamic = _layers(folder, "p") + RHO_G * G * DX * (np.arange(CELLS[1]) + 0.5)
    inlet_half = _inlet_pressure(folder) - dynamic[0]
    first_face = dynamic[0] - dynamic[1]
    assert inlet_half == pytest.approx(0.5 * first_face, rel=0.3), (inlet_half, first_face)
    bed = _inlet_pressure(folder) - dynamic[4]
    expected = wen_yu_gradient(U_SUP, eps[0]) * 3 * DX
    assert bed == pytest.approx(expected, rel=0.1), f"bed drop {bed:.4f} Pa, Wen-Yu {expected:.4f} Pa"


def test_first_layer_gas_velocity_carries_the_inflow(frozen_bed: tuple[Path, SolverCase]) -> None:
    folder, _ = frozen_bed
    flux = _layer_flux(folder)
    assert flux[0] == pytest.approx(U_SUP, rel=0.05), f"eps u_y by layer {np.round(flux[:4], 4)}"
    assert flux[1] == pytest.approx(U_SUP, rel=0.05), f"eps u_y by layer {np.round(flux[:4], 4)}"


def test_domain_momentum_balance(frozen_bed: tuple[Path, SolverCase]) -> None:
    folder, case = frozen_bed
    header, rows = read_csv(folder / "monitors/conservation.csv")
    fy = rows[-1][header.index("fluid_force_y")]
    area = case.box[0] * case.box[2]
    buoyancy = RHO_G * G * case.particle_volume()
    lhs = area * (_inlet_pressure(folder) - RHO_G * G * case.box[1])
    assert fy > 0
    assert lhs == pytest.approx(fy - buoyancy, rel=5e-3), f"A dp {lhs:.6g} N vs F_y - B {fy - buoyancy:.6g} N"
