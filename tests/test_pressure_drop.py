"""Pressure drop of a frozen packed bed at the inlet (the check-4 deficit, issue 3).

A fixed bed fills the bottom three layers of a 6 x 12 x 3 box of 2 mm cells, one
particle at each cell centre, so every bed cell has the same eps = 0.887 (Wen-Yu
branch of Gidaspow); gas at 0.3 m/s. Model A's gas momentum in a fixed bed is
-eps grad p = beta u, so between the inlet face and the first cell centre (half a
cell) the pressure falls by beta u / eps dy/2, and each cell carries eps u = U_sup. With the inlet's HbyA set to U_b (plain fixedFluxPressure
behaviour) that half cell had no pressure drop and the first layer half its gas
velocity, drag and pressure-gradient force: the fluidized-bed check read 11 % low.
Also the whole-domain balance A (p_in - rho_g g L_y) = F_y - rho_g g V_s (F_y the
fluid force on the particles, from the conservation log), to 1.5 %: the cell velocity
is reconstructed from the face fluxes (coupling/README.md), not the momentum equation's
own solution next to the inlet and the bed surface; measured 1.1 % (0.1 % before). Gas walls are
slip: with no-slip walls the wall shear on the gas is a further term of the balance.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from fixtures.built import require_built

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
                      function_objects=patch_average("inletPressure", "p", "inlet"),
                      drag_model="GidaspowSharp")  # Wen-Yu exactly at eps 0.887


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
    """The half cell next to the inlet falls like the bed interior: half the drop of
    the first interior face, which is Wen-Yu's (measured: 0.9998 and 1.0002). Before:
    zero (HbyA_b = U_b), then 1.12x with the first face 1.13x, an excess of
    0.15 rho U_sup^2 (measured at U_sup 0.15, 0.3, 0.6 m/s, independent of dt): the
    momentum matrix saw the superficial U_sup at the inlet instead of U_sup/eps
    (coupling/README.md, "Inlet"). The bed drop (inlet face to the first empty cell
    centre) is 3 cells of Wen-Yu less the momentum the gas loses at the bed surface."""
    folder, case = frozen_bed
    eps = _layers(folder, "voidfraction")
    assert eps[:3] == pytest.approx(1 - math.pi / 6 * D_P**3 / DX**3, rel=1e-9), eps[:4]
    assert eps[3] == pytest.approx(1.0)
    dynamic = _layers(folder, "p") + RHO_G * G * DX * (np.arange(CELLS[1]) + 0.5)
    inlet_half = _inlet_pressure(folder) - dynamic[0]
    first_face = dynamic[0] - dynamic[1]
    per_cell = wen_yu_gradient(U_SUP, eps[0]) * DX
    assert inlet_half == pytest.approx(0.5 * first_face, rel=5e-3), (inlet_half, first_face)
    assert first_face == pytest.approx(per_cell, rel=5e-3), (first_face, per_cell)
    bed = _inlet_pressure(folder) - dynamic[4]
    expected = 3 * per_cell - RHO_G * U_SUP * (U_SUP / eps[0] - U_SUP)
    assert bed == pytest.approx(expected, rel=1e-2), f"bed drop {bed:.4f} Pa, Wen-Yu less momentum {expected:.4f} Pa"


def test_first_layer_gas_velocity_carries_the_inflow(frozen_bed: tuple[Path, SolverCase]) -> None:
    folder, _ = frozen_bed
    flux = _layer_flux(folder)
    assert flux[0] == pytest.approx(U_SUP, rel=0.05), f"eps u_y by layer {np.round(flux[:4], 4)}"
    assert flux[1] == pytest.approx(U_SUP, rel=0.05), f"eps u_y by layer {np.round(flux[:4], 4)}"


def test_domain_momentum_balance(frozen_bed: tuple[Path, SolverCase]) -> None:
    """A (p_in - rho_g g L_y) = F_y - B - rho_g U_sup A (u_in - u_out): the gas enters
    the bed at u_in = U_sup/eps and leaves above it at U_sup, so it loses momentum
    (0.0137 Pa here, 7 % of the bed drop). Measured 1.3 %: the fluid force misses
    part of the top bed layer's pressure-gradient force, whose cell gradient is the
    mean of its face gradients across the bed surface (coupling/README.md, "Known
    limits"); the pressure drop itself is 3 cells of Wen-Yu less the momentum to
    0.01 %. Before the inlet U_b fix the balance without the momentum term held to
    1.1 % only because an inlet excess of 0.15 rho U_sup^2 nearly cancelled it."""
    folder, case = frozen_bed
    header, rows = read_csv(folder / "monitors/conservation.csv")
    fy = rows[-1][header.index("fluid_force_y")]
    area = case.box[0] * case.box[2]
    buoyancy = RHO_G * G * case.particle_volume()
    eps_in = _layers(folder, "voidfraction")[0]
    momentum = RHO_G * U_SUP * area * (U_SUP / eps_in - U_SUP)
    lhs = area * (_inlet_pressure(folder) - RHO_G * G * case.box[1])
    assert fy > 0
    assert lhs == pytest.approx(fy - buoyancy - momentum, rel=1.5e-2), (
        f"A dp {lhs:.6g} N vs F_y - B - mdot du {fy - buoyancy - momentum:.6g} N")


# --- a packed bed with a sharp surface (issue 3: cell velocity where eps varies) -----------
#
# 8 spheres of 0.9 mm at the quarter points of every 2 mm cell of the bottom four layers
# of a 2 x 12 x 2 column: all satellites inside their cell, so each bed cell has the same
# eps = 0.618 (Ergun branch) and the layer above is empty: eps jumps 0.62 -> 1 across one
# face. A plug flow: eps u = U_sup in every cell, and the bed drop is Ergun's.

SHARP_CELLS = (2, 12, 2)
SHARP_D = 0.9e-3
SHARP_LAYERS = 4
SHARP_U = 0.2
SHARP_END = 0.02


def ergun_gradient(u_sup: float, eps: float, d: float) -> float:
    """-dp/dy of a fixed bed, Ergun (1952) = beta u / eps with Gidaspow's Ergun beta and
    u = u_sup / eps (model A), Pa/m."""
    return (150 * (1 - eps) ** 2 * MU_G * u_sup / (eps**3 * d**2)
            + 1.75 * (1 - eps) * RHO_G * u_sup**2 / (eps**3 * d))


def _sharp_case() -> SolverCase:
    q = DX * np.array([0.25, 0.75])
    pos = np.array([(i * DX + x, j * DX + y, k * DX + z)
                    for j in range(SHARP_LAYERS) for i in range(SHARP_CELLS[0]) for k in range(SHARP_CELLS[2])
                    for x in q for y in q for z in q])
    return SolverCase(cells=SHARP_CELLS, dx=DX, positions=pos, diameter=SHARP_D, u_superficial=SHARP_U,
                      end_time=SHARP_END, write_interval=SHARP_END, max_delta_t=5e-4, frozen=True,
                      gas_slip_walls=True, function_objects=patch_average("inletPressure", "p", "inlet"),
                      drag_model="GidaspowSharp")  # Ergun exactly at eps 0.618


@pytest.fixture(scope="module")
def sharp_bed(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = write_case(tmp_path_factory.mktemp("sharp_bed") / "run", _sharp_case())
    prepare_and_solve(folder, 1)
    return folder


def _sharp_layers(folder: Path, name: str) -> np.ndarray:
    values = np.array(read_internal_scalar_field(folder / f"{SHARP_END:g}" / name))
    return values.reshape(SHARP_CELLS[2], SHARP_CELLS[1], SHARP_CELLS[0]).mean(axis=(0, 2))


def _sharp_uy(folder: Path) -> np.ndarray:
    text = (folder / f"{SHARP_END:g}" / "U").read_text()
    body = text[text.index("internalField"):]
    n = math.prod(SHARP_CELLS)
    values = np.array(re.sub(r"[()]", " ", body[body.index("(") + 1:]).split()[:3 * n], dtype=float)
    return values.reshape(SHARP_CELLS[2], SHARP_CELLS[1], SHARP_CELLS[0], 3)[..., 1]


def test_plug_flow_cell_velocity_where_eps_jumps(sharp_bed: Path) -> None:
    """Every cell's interstitial velocity is U_sup / eps_cell to 0.5 %, the packed cells
    under the bed surface and the inlet cells included."""
    eps = np.array(read_internal_scalar_field(sharp_bed / f"{SHARP_END:g}" / "voidfraction")).reshape(
        SHARP_CELLS[2], SHARP_CELLS[1], SHARP_CELLS[0])
    assert eps[:, :SHARP_LAYERS].min() == pytest.approx(eps[:, :SHARP_LAYERS].max(), rel=1e-12)
    assert eps[:, SHARP_LAYERS] == pytest.approx(1.0)
    ratio = _sharp_uy(sharp_bed) * eps / SHARP_U
    layers = ratio.mean(axis=(0, 2))
    assert np.abs(ratio - 1).max() < 5e-3, f"eps u_y / U_sup by layer {np.round(layers, 4)}"


def test_sharp_bed_surface_carries_ergun(sharp_bed: Path) -> None:
    """Bed drop (inlet face to the first empty layer, hydrostatic part removed) within
    1 % of Ergun at the bed's eps (measured 0.997: the gas decelerating at the surface
    regains 0.7 %), and the fluid force on the bed within 5 % (measured 0.976: the top
    layer's pressure-gradient force, coupling/README.md "Known limits"). Before the
    series face flux: 0.982 and 0.975, the surface face 23 % under a half cell."""
    eps = _sharp_layers(sharp_bed, "voidfraction")[0]
    dynamic = _sharp_layers(sharp_bed, "p") + RHO_G * G * DX * (np.arange(SHARP_CELLS[1]) + 0.5)
    height = SHARP_LAYERS * DX
    expected = ergun_gradient(SHARP_U, eps, SHARP_D) * height
    bed = _inlet_pressure(sharp_bed) - dynamic[SHARP_LAYERS]
    area = SHARP_CELLS[0] * SHARP_CELLS[2] * DX**2
    header, rows = read_csv(sharp_bed / "monitors/conservation.csv")
    case = _sharp_case()
    drag = rows[-1][header.index("fluid_force_y")] - RHO_G * G * case.particle_volume()
    assert bed == pytest.approx(expected, rel=0.01), f"bed drop {bed:.4f} Pa, Ergun {expected:.4f} Pa"
    assert drag / area == pytest.approx(expected, rel=0.05), f"F/A {drag / area:.4f} Pa, Ergun {expected:.4f} Pa"


# --- the ideal-gas solver: inlet HbyA and the plug-flow cell velocity (issue 6) ----------
#
# cfdDemRhoFoam on the lumped-cooling column of harness/verification/thermal.py: 1 x 10 x 1
# cells of 2 mm, one 1 mm bead at every cell centre (eps = 0.935 everywhere), slip walls,
# U_sup = 0.5 m/s, gas temperature held. Before: HbyA_b = U_b at the inlet and the cell
# velocity from HbyA + rAU reconstruct(force): 0.485, 0.521, 0.544, 0.541 m/s in the
# first four cells against U_sup/eps = 0.535 m/s.

RHO_END = 0.03


@pytest.fixture(scope="module")
def ideal_gas_column(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, float]:
    from dataclasses import replace

    from harness.verification import thermal

    require_built(thermal.SOLVER)
    case, setup, u_sup = thermal.lumped_case()
    case = replace(case, end_time=RHO_END, function_objects=patch_average("inletPressure", "p", "inlet"))
    folder = thermal.write_thermal_folder(tmp_path_factory.mktemp("rho_column") / "run", case, setup, "rho_column")
    thermal._run(folder, "ideal-gas column")
    return folder, u_sup


def test_ideal_gas_plug_flow_cell_velocity(ideal_gas_column: tuple[Path, float]) -> None:
    folder, u_sup = ideal_gas_column
    eps = np.array(read_internal_scalar_field(folder / f"{RHO_END:g}" / "voidfraction"))
    text = (folder / f"{RHO_END:g}" / "U").read_text()
    body = text[text.index("internalField"):]
    uy = np.array(re.sub(r"[()]", " ", body[body.index("(") + 1:]).split()[:30], dtype=float)[1::3]
    ratio = eps * uy / u_sup  # rho varies by < 1e-4 along the column (T held, p ~ 1 atm)
    assert np.abs(ratio - 1).max() < 5e-3, f"eps u_y / U_sup by cell {np.round(ratio, 4)}"


def test_ideal_gas_inlet_half_cell_carries_its_pressure_drop(ideal_gas_column: tuple[Path, float]) -> None:
    """Uniform bed from the inlet up: the inlet half cell falls by half an interior
    cell's drop (with HbyA_b = U_b the inlet face gradient is only rho g) and every
    face as the interior ones. Before the inlet U_b fix (coupling/README.md, "Inlet")
    the half cell fell 0.65 of a face drop and the first interior face 1.15x the
    others: the momentum matrix saw U_sup instead of U_sup/eps at the inlet."""
    folder, _ = ideal_gas_column
    p = np.array(read_internal_scalar_field(folder / f"{RHO_END:g}" / "p"))
    rho = 101325.0 * 0.028013 / (8.314462618 * 293.15)
    dynamic = p + rho * G * 2e-3 * (np.arange(10) + 0.5)
    faces = dynamic[:-1] - dynamic[1:]
    inlet_half = _inlet_pressure(folder) - dynamic[0]
    assert faces[0:8] == pytest.approx(faces[2], rel=0.02), faces
    assert inlet_half == pytest.approx(0.5 * faces[2], rel=0.02), (inlet_half, faces[:3])
