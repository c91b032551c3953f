"""Integration: a tiny fluidized bed runs in cfdDemFoam, writes the run-folder outputs
of contracts/RUN_FOLDER.md (monitor CSVs, timing.json, restart files, VTK particles),
and resumes from its last written time without duplicate monitor samples."""

from __future__ import annotations

import json
import math
import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from fixtures.solver_case import SolverCase, write_case
from harness.run_folder.options import MonitorOption
from fixtures.solver_run import prepare_and_solve, read_csv, read_internal_scalar_field

pytestmark = pytest.mark.integration

CELLS = (8, 20, 4)
DX = 1.38e-3
D_P = 1.2e-3
MONITORS = (
    MonitorOption("voidfraction_low", "gasVolumeFraction", 0.001,
                  (((0, 0, 0), (0.00552, 0.00552, 0.00552)), ((0.00552, 0, 0), (0.01104, 0.00552, 0.00552)),
                   ((0, 0.025, 0), (0.01104, 0.0276, 0.00552)))),
    MonitorOption("velocity_low", "particleVelocity", 0.001,
                  (((0, 0, 0), (0.01104, 0.004, 0.00552)), ((0, 0.025, 0), (0.01104, 0.0276, 0.00552)))),
    MonitorOption("typeHeights", "particleTypeHeight", 0.001),
)

def _bed() -> SolverCase:
    """About 170 particles on a loose lattice with two types, fluidized at 3 U_mf."""
    r = D_P / 2
    xs = np.linspace(r, CELLS[0] * DX - r, 7)
    zs = np.linspace(r, CELLS[2] * DX - r, 4)
    ys = r + 1.3 * D_P * np.arange(6)
    pos = np.array([(x, y, z) for y in ys for z in zs for x in xs])
    types = np.where(np.arange(len(pos)) % 2 == 0, 1, 2)
    return SolverCase(cells=CELLS, dx=DX, positions=pos, types=types, u_superficial=0.9,
                      end_time=0.004, write_interval=0.002, conservation_log=False)


@pytest.fixture(scope="module")
def bed_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, str]:
    folder = write_case(tmp_path_factory.mktemp("bed") / "run", _bed(), MONITORS)
    proc = prepare_and_solve(folder, 1, log="log.cfdDemFoam")
    return folder, proc.stdout


def test_run_prints_time_every_step_and_ends(bed_run: tuple[Path, str]) -> None:
    folder, out = bed_run
    times = [float(t) for t in re.findall(r"^Time = (\S+)$", out, flags=re.M)]
    assert len(times) >= 40 and times == sorted(times)
    assert times[-1] == pytest.approx(0.004, abs=1e-12)
    steps = [int(n) for n in re.findall(r"\((\d+) DEM steps\)", out)]
    assert len(steps) == len(times) and all(n >= 1 for n in steps)
    # every gas step is a whole number of DEM steps and never above maxDeltaT = 1e-4
    assert max(steps) <= 32 and sum(steps) * 3.125e-6 == pytest.approx(0.004, rel=1e-9)


def test_monitor_csvs_follow_the_contract(bed_run: tuple[Path, str]) -> None:
    folder, _ = bed_run
    header, rows = read_csv(folder / "monitors/voidfraction_low.csv")
    assert header == ["time", "eps_0", "eps_1", "eps_2"]
    assert [r[0] for r in rows] == pytest.approx([0.001, 0.002, 0.003, 0.004], abs=1e-9)
    for r in rows:
        assert 0.2 < r[1] < 1 and 0.2 < r[2] < 1  # bed region holds particles
        assert r[3] == pytest.approx(1.0)         # freeboard holds none
    header, rows = read_csv(folder / "monitors/velocity_low.csv")
    assert header == ["time", "n_0", "ux_0", "uy_0", "uz_0", "n_1", "ux_1", "uy_1", "uz_1"]
    text = (folder / "monitors/velocity_low.csv").read_text().splitlines()[1:]
    assert all(line.endswith(",0,nan,nan,nan") for line in text), "empty box must give nan"
    assert all(r[1] > 0 for r in rows)
    header, rows = read_csv(folder / "monitors/typeHeights.csv")
    assert header == ["time", "n_1", "ymean_1", "n_2", "ymean_2"]
    n = len(_bed().positions)
    assert all(r[1] + r[3] == n for r in rows)
    # the loose lattice settles, but the gas carries part of its weight: the mean
    # drop after 4 ms stays well below free fall (0.5 g t^2; the floor layer cannot fall)
    y0 = float(np.mean(_bed().positions[:, 1]))
    free_fall_drop = 0.5 * 9.81 * 0.004**2
    for t_index in (2, 4):
        drop = y0 - rows[-1][t_index]
        assert 0 < drop < 0.75 * free_fall_drop, (drop, free_fall_drop)


def test_timing_restart_and_particle_files(bed_run: tuple[Path, str]) -> None:
    folder, _ = bed_run
    timing = json.loads((folder / "timing.json").read_text())
    for key in ("wall_time_s", "dem_s", "gas_s", "coupling_s", "io_s", "n_gas_steps", "n_dem_steps"):
        assert key in timing
    assert timing["n_dem_steps"] == round(0.004 / 3.125e-6)
    assert 0 < timing["dem_s"] + timing["gas_s"] + timing["coupling_s"] + timing["io_s"] <= timing["wall_time_s"]
    assert len(timing["peak_rss_mb"]) == 1 and 10 < timing["peak_rss_mb"][0] < 1024
    for t in ("0.002", "0.004"):
        assert (folder / "dem/restart" / f"{t}.restart").is_file()
        assert (folder / t / "U").is_file() and (folder / t / "voidfraction").is_file()
    vtk = sorted((folder / "dem").glob("particles_*.vtk"))
    assert len(vtk) == 3
    assert f"POINTS {len(_bed().positions)} double" in vtk[-1].read_text()


def test_resume_continues_monitors_without_duplicates(bed_run: tuple[Path, str]) -> None:
    folder, _ = bed_run
    control = folder / "system/controlDict"
    control.write_text(re.sub(r"endTime\s+[^;]+;", "endTime 0.006;", control.read_text()))
    proc = prepare_and_solve(folder, 1, log="log.cfdDemFoam.resume")
    assert 'restart "dem/restart/0.004.restart"' in proc.stdout
    first = float(re.search(r"^Time = (\S+)$", proc.stdout, flags=re.M).group(1))
    assert 0.004 < first <= 0.0041 + 1e-12
    for name in ("voidfraction_low", "velocity_low", "typeHeights"):
        _, rows = read_csv(folder / f"monitors/{name}.csv")
        times = [r[0] for r in rows]
        assert times == pytest.approx([0.001, 0.002, 0.003, 0.004, 0.005, 0.006], abs=1e-9), name
    _, rows = read_csv(folder / "monitors/typeHeights.csv")
    assert rows[-1][1] + rows[-1][3] == len(_bed().positions)


def test_unknown_coupling_key_is_an_error(tmp_path: Path) -> None:
    folder = write_case(tmp_path / "run", _bed(), MONITORS)
    props = folder / "constant/couplingProperties"
    props.write_text(props.read_text().replace("couplingInterval", "dragModle Gidaspow;\ncouplingInterval"))
    proc = prepare_and_solve(folder, 1, check=False)
    assert proc.returncode != 0
    assert "Unknown key 'dragModle'" in proc.stdout + proc.stderr


def test_sheared_mesh_is_rejected_by_the_box_locator(tmp_path: Path) -> None:
    """A mesh whose cells are not axis-aligned boxes (top face shifted by half a
    cell) cannot use the tensor-product locator: the solver stops with a clear error."""
    case = replace(_bed(), top_shear=0.5 * DX)
    folder = write_case(tmp_path / "run", case, MONITORS)
    proc = prepare_and_solve(folder, 1, check=False)
    assert proc.returncode != 0
    assert "is not an axis-aligned box with 8 corners" in proc.stdout + proc.stderr


def test_graded_mesh_is_a_tensor_grid(tmp_path: Path) -> None:
    """Three x blocks of different width (a tensor-product grid) run to the end."""
    blocks = ((3, 1.5 * DX), (2, DX), (3, 1.5 * DX))
    case = replace(_bed(), x_blocks=blocks, end_time=0.001, write_interval=0.001)
    folder = write_case(tmp_path / "run", case, MONITORS)
    proc = prepare_and_solve(folder, 1)
    assert re.search(r"^boxCellLocator: \(8 20 4\) cells", proc.stdout, re.M)
    times = [float(t) for t in re.findall(r"^Time = (\S+)$", proc.stdout, flags=re.M)]
    assert times[-1] == pytest.approx(0.001, abs=1e-12)


# --- gas step after a step shortened to land on a write time (issue 3) --------------------

STEP_DEM = 4  # maxDeltaT in DEM steps
WRITE_DEM = 42  # write interval in DEM steps: 9 x 4, then 6 left, split into 3 + 3


def test_gas_step_recovers_after_landing_on_a_write_time(tmp_path: Path) -> None:
    """maxDeltaT = 4 DEM steps, writes every 42: each write is reached by two 3-step
    steps. The steps after a write must return to 4 within two steps (before the fix
    the 1.2x growth acted on the 3-step step taken: floor(3.6) = 3, stuck at 3)."""
    dt_dem = SolverCase(cells=(2, 4, 2), dx=2e-3, positions=np.zeros((0, 3))).dem_time_step
    pos = np.array([(1e-3, 1e-3, 1e-3), (3e-3, 1e-3, 3e-3)])
    case = SolverCase(cells=(2, 4, 2), dx=2e-3, positions=pos, u_superficial=0.05,
                      end_time=3 * WRITE_DEM * dt_dem, write_interval=WRITE_DEM * dt_dem,
                      max_delta_t=STEP_DEM * dt_dem, conservation_log=False)
    folder = write_case(tmp_path / "run", case)
    proc = prepare_and_solve(folder, 1)
    steps = [int(n) for n in re.findall(r"\((\d+) DEM steps\)", proc.stdout)]
    ends = np.cumsum(steps)
    assert ends[-1] == 3 * WRITE_DEM
    landings = [i for i, e in enumerate(ends[:-1]) if e % WRITE_DEM == 0]
    assert len(landings) == 2 and all(steps[i] < STEP_DEM for i in landings), steps
    for i in landings:
        assert STEP_DEM in steps[i + 1:i + 3], f"DEM steps per gas step {steps}"
    assert steps[:3] == [STEP_DEM] * 3, steps


# --- gas volume fraction floor (issue 10) -------------------------------------------------


@pytest.mark.timeout(300)
def test_over_packed_cell_is_clamped_for_the_gas_and_logged(tmp_path: Path) -> None:
    """Six overlapping 1.2 mm particles near the centre of one 2 mm cell (all
    satellites inside it): deposited eps = 1 - 6 V_p / V_c = 0.321 < 0.36, so the gas
    equations use 0.36 there (coupling/README.md, "Gas volume fraction floor"); five in
    another cell give 0.434, not clamped. The log names the count at start and at each
    write, the written voidfraction keeps the deposited value and the run stays finite."""
    d, dx = 1.2e-3, 2e-3
    offsets = 1e-4 * np.array([(0, 0, 0), (1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1)])
    packed = np.array([dx / 2, dx / 2, dx / 2]) + offsets
    loose = np.array([dx / 2, 2.5 * dx, dx / 2]) + offsets[:5]
    case = SolverCase(cells=(2, 4, 2), dx=dx, positions=np.vstack([packed, loose]), diameter=d,
                      u_superficial=0.05, end_time=0.002, write_interval=0.001, max_delta_t=2.5e-4,
                      frozen=True, gas_slip_walls=True, conservation_log=False)
    folder = write_case(tmp_path / "run", case)
    proc = prepare_and_solve(folder, 1)
    lines = re.findall(r"Gas voidfraction floor 0\.36: (\d+) cells clamped \(deposited min (\S+)\)", proc.stdout)
    assert len(lines) == 3, proc.stdout[-2000:]  # start and two write times
    eps_packed = 1 - 6 * math.pi / 6 * d**3 / dx**3
    for count, eps_min in lines:
        assert int(count) == 1
        assert float(eps_min) == pytest.approx(eps_packed, rel=1e-9)
    written = np.array(read_internal_scalar_field(folder / "0.002" / "voidfraction"))
    assert written.min() == pytest.approx(eps_packed, rel=1e-9)
    assert np.sum(written < 0.36) == 1
    assert re.search(r"since the last write at most 1 per step, (\d+) cell-steps in \1 gas steps", proc.stdout)
