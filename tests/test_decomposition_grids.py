"""The coupled solver on 2-D and 3-D processor grids gives the 1-rank result.

A small bi-disperse bed (16 x 24 x 8 cells of 1.375 mm; 781 spheres, 1.2 mm of
1000 kg/m^3 and 1.5 mm of 2500 kg/m^3, in a random loose packing up to 19 mm,
U = 0.6 m/s) runs 10 ms on 1 rank (1 1 1), on 4 ranks (2 2 1) and on 8 ranks
(2 2 2). The y split at 16.5 mm cuts the bed, so particles and ghost contacts cross
rank boundaries in all three directions. Rank counts above the machine's cores run
oversubscribed (harness.toolchain_env sets it): this test checks results only,
never time.

Why round-off tolerances hold: the linear solvers run to 1e-13 with relTol 0
(as check 7, harness/verification/decomposition.py), so a decomposition changes only
the summation order of ghost forces and of parallel reductions; over 10 ms (100
collision times) of a loose random packing that has not yet collapsed, round-off
is not amplified chaotically (check 7 saw that only after ~30 ms of a collapsing
bed). Measured vs 1 1 1, every sample of the run, 2 2 1 / 2 2 2: mean heights 1.2e-15 /
1.2e-15 relative, bed void fraction 2.2e-14 / 9.0e-15, inlet pressure 5.8e-12 /
3.8e-12, particle volume 9.5e-15 / 9.5e-15 (the mean heights move by 0.4 mm
meanwhile). Tolerances: 1e-12 for the particle quantities and 1e-9 for the pressure
(about 100x and more above the measured, far below any physical difference: a
particle lost at a rank boundary changes the volume by 1e-3, a wrong grid order stops
the solver). Run time: 1 rank 11 s; 2 2 2 took 490 s on the development machine
under a load of 25-30 from other work (each rank waits in the allreduce of the PCG
that solves GAMG's coarsest level to 1e-13, every iteration a global reduction
waiting for 8 ranks to be scheduled); on an idle 2-core machine it is much shorter.
Particle count is an integer (exact); the total mass is n_1 m_1 + n_2 m_2 with the
two densities chosen apart, so a lost, duplicated or re-typed particle changes it.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from harness.verification.liggghts import ContactSpec, ParticleType
from harness.spec.particle_physics import count_for_solid_fraction, random_sequential_addition
from harness.verification.verification_case import Box, VerificationCase, write_run_folder
from harness.verification.solver import patch_average_block, read_function_object, read_monitor, run_case

pytestmark = pytest.mark.verification

DX = 1.375e-3
BOX = Box(16 * DX, 24 * DX, 8 * DX, 16, 24, 8)
SMALL = ParticleType(1.2e-3, 1000.0)
LARGE = ParticleType(1.5e-3, 2500.0)
BED_TOP = 0.019
END_TIME = 0.01
SAMPLE = 0.001
GRIDS = {1: (1, 1, 1), 4: (2, 2, 1), 8: (2, 2, 2)}
# relative tolerances (module docstring: measured round-off x 100 and more)
HEIGHT_TOL = 1e-12
VOID_FRACTION_TOL = 1e-12
PRESSURE_TOL = 1e-9
VOLUME_TOL = 1e-12


def _positions() -> tuple[np.ndarray, np.ndarray]:
    """Random loose packing (solid fraction 0.3, seeded) at the large diameter, types
    alternating: oblique contacts within the first milliseconds."""
    n = count_for_solid_fraction(0.3, BOX.lx * BED_TOP * BOX.lz, LARGE.diameter)
    pos, _ = random_sequential_addition((BOX.lx, BED_TOP, BOX.lz), [n], [LARGE.diameter], seed=2202)
    return pos, np.where(np.arange(len(pos)) % 2 == 0, 1, 2)


def build_case() -> VerificationCase:
    pos, types = _positions()
    bed_box = [((0.0, 0.0, 0.0), (BOX.lx, BED_TOP, BOX.lz))]
    return VerificationCase(
        box=BOX, types=[SMALL, LARGE], contact=ContactSpec.from_collision_time(SMALL, 1e-4, 0.95, 0.95),
        particle_type=types, positions=pos, inlet_table=[(0.0, 0.6), (10.0, 0.6)], end_time=END_TIME,
        max_delta_t=5e-4, write_interval=END_TIME, conservation_log=True,
        monitors={"typeHeights": {"type": "particleTypeHeight", "interval": SAMPLE},
                  "bedVoidFraction": {"type": "gasVolumeFraction", "interval": SAMPLE, "boxes": bed_box}},
        function_objects=patch_average_block("inletPressure", "p", "inlet"),
        solver_tolerance=1e-13, p_rel_tol=0.0,
    )


def _run(root: Path, np_: int) -> Path:
    folder = write_run_folder(root / f"grid_np{np_}", replace(build_case(), decomposition=GRIDS[np_]), f"grid_np{np_}")
    run_case(folder, timeout_s=900.0, label=f"grid np{np_}")
    return folder


@pytest.fixture(scope="module")
def serial_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return _run(tmp_path_factory.mktemp("decomposition_grids"), 1)


def _rel(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-300)))


@pytest.mark.timeout(1500)
@pytest.mark.parametrize("np_", [4, 8])
def test_grid_gives_the_serial_bed(serial_run: Path, np_: int, tmp_path: Path) -> None:
    one, many = serial_run, _run(tmp_path, np_)
    h1, hn = read_monitor(one, "typeHeights"), read_monitor(many, "typeHeights")
    assert len(h1) == len(hn) >= END_TIME / SAMPLE - 1
    np.testing.assert_allclose(hn["time"], h1["time"], rtol=0, atol=1e-12)
    n_start = np.bincount(build_case().particle_type, minlength=3)[1:]
    for t in (1, 2):
        assert (hn[f"n_{t}"] == h1[f"n_{t}"]).all() and (h1[f"n_{t}"] == n_start[t - 1]).all(), \
            f"type {t} count differs from the {n_start[t - 1]} inserted"
    mass = [float(h["n_1"].iloc[-1]) * SMALL.mass + float(h["n_2"].iloc[-1]) * LARGE.mass for h in (h1, hn)]
    assert mass[1] == mass[0]
    # the bed has moved by many round-off units: the comparison is not trivial
    assert abs(h1["ymean_2"].iloc[-1] - h1["ymean_2"].iloc[0]) > 1e-4
    for t in (1, 2):
        rel = _rel(hn[f"ymean_{t}"].to_numpy(), h1[f"ymean_{t}"].to_numpy())
        assert rel <= HEIGHT_TOL, f"mean height of type {t}: {rel:.2e} relative (np{np_} vs np1)"
    e1, en = read_monitor(one, "bedVoidFraction"), read_monitor(many, "bedVoidFraction")
    rel = _rel(en["eps_0"].to_numpy(), e1["eps_0"].to_numpy())
    assert rel <= VOID_FRACTION_TOL, f"bed void fraction: {rel:.2e} relative (np{np_} vs np1)"
    c1 = pd.read_csv(one / "monitors/conservation.csv")
    cn = pd.read_csv(many / "monitors/conservation.csv")
    assert len(c1) == len(cn)
    volume = (n_start * [SMALL.diameter**3, LARGE.diameter**3]).sum() * np.pi / 6
    for c in (c1, cn):
        assert _rel(c["particle_volume"].to_numpy(), np.full(len(c), volume)) <= VOLUME_TOL
        assert _rel(c["solid_volume_in_cells"].to_numpy(), c["particle_volume"].to_numpy()) <= VOLUME_TOL
    p1 = read_function_object(one, "inletPressure", "surfaceFieldValue.dat")
    pn = read_function_object(many, "inletPressure", "surfaceFieldValue.dat")
    assert p1.shape == pn.shape
    np.testing.assert_allclose(pn[:, 0], p1[:, 0], rtol=0, atol=1e-12)
    rel = _rel(pn[:, 1], p1[:, 1])
    assert rel <= PRESSURE_TOL, f"inlet pressure (pressure drop): {rel:.2e} relative (np{np_} vs np1)"
