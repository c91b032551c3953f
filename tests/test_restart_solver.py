"""Integration (issue 9): the real coupled solvers killed with SIGKILL and resumed
through the harness (``python -m harness.execution.task``, the code path of
``harness run`` and ``harness submit``), against an uninterrupted run of the same
folder; and cfdDemRhoFoam on 1 vs 2 ranks.

Kill points: mid-run (samples written after the last write time), and at the moment
of a write: the test polls for the new DEM restart file at a high rate and kills as
soon as it appears; since the gas folders may or may not have been written by then,
it then lays down the exact on-disk state a kill between the two writes leaves (the
restart present, no gas time folder on any rank) before resuming.

Tolerance of resumed vs uninterrupted values: a resumed run need not be bitwise the
same run. Its gas fields come from the ASCII time folder (writePrecision 12: relative
error <= 5e-13) and LIGGGHTS rebuilds its neighbour lists from the restart file (a
different summation order of contact forces, ~1e-16); the first DEM steps use the
fluid forces stored in the restart file. The decomposition check
(harness/verification/decomposition.py) measured such seeds growing to ~1e-12 in
0.03 s of a collapsing bed; these runs continue for at most 3 ms. Every monitor value
must agree to RESUME_RTOL = 1e-9 relative (RESUME_ATOL = 1e-12 for values near 0:
velocities here are ~1e-2 m/s, heights ~4e-3 m). Measured: cfdDemFoam void fractions
and mean heights identical in all 15 printed digits, box mean velocities to 7e-15
relative (1e-16 m/s); cfdDemRhoFoam mean particle temperature to 4e-15. A wrong restart is far
outside: the drag coefficient recomputed from the written gas velocity instead of
the stored one gave 8e-5 within one gas step; a particle temperature reset to its
initial value would give 1e-2.
"""

from __future__ import annotations

import math
import os
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from fixtures.built import needs_built, require_built

from harness.execution.run_state import gas_roots, latest_written_time, load_run_state, written_times
from harness.toolchain_env import foam_environment
from harness.verification import thermal
from harness.verification.liggghts import ContactSpec, ParticleType
from harness.spec.particle_physics import box_lattice
from harness.verification.verification_case import Box, VerificationCase, write_run_folder

pytestmark = pytest.mark.integration

REPO_ROOT = Path(__file__).resolve().parent.parent
RESUME_RTOL = 1e-9
RESUME_ATOL = 1e-12

# Few gas and DEM steps: on a loaded 2-core machine each MPI exchange of a 2-rank
# run waits for both ranks to be scheduled.
END_TIME = 0.004
WRITE_INTERVAL = 0.001
SAMPLE_INTERVAL = 0.00025
GLASS = ParticleType(1.0e-3, 2500.0)
BOX = Box(8e-3, 20e-3, 4e-3, 4, 10, 2)
TAU_COLL = 4e-4  # soft contacts: DEM step tau_coll / 32 = 1.25e-5 s
DEM_STEPS_PER_WRITE = 80  # WRITE_INTERVAL / DEM step


_needs = needs_built  # the test fails, naming the binary and `make setup`, when it is not built


def _bed(ranks: int, monitors: dict[str, dict[str, object]]) -> VerificationCase:
    """75 glass beads of 1 mm on a loose lattice (1.5 d) collapsing in a weak
    upflow: every particle moves and collides within the run."""
    pos = box_lattice(BOX.lx, BOX.lz, GLASS.diameter, 8e-3, 1.5 * GLASS.diameter)
    return VerificationCase(
        box=BOX, types=[GLASS], contact=ContactSpec.from_collision_time(GLASS, TAU_COLL, 0.9, 0.9), tau_coll=TAU_COLL,
        particle_type=np.ones(len(pos), dtype=int), positions=pos,
        inlet_table=[(0.0, 0.2), (10.0, 0.2)], end_time=END_TIME, max_delta_t=2.5e-4,
        write_interval=WRITE_INTERVAL, decomposition=(2, 1, 1) if ranks == 2 else (1, 1, 1),
        monitors=monitors, mu_gas=1.75e-5, solver_tolerance=1e-10, p_rel_tol=0.0,
    )


GAS_MONITORS: dict[str, dict[str, object]] = {
    "voidfraction": {"type": "gasVolumeFraction", "interval": SAMPLE_INTERVAL,
                     "boxes": [[[0, 0, 0], [4e-3, 4e-3, 4e-3]], [[4e-3, 0, 0], [8e-3, 4e-3, 4e-3]],
                               [[0, 4e-3, 0], [8e-3, 8e-3, 4e-3]]]},
    "velocity": {"type": "particleVelocity", "interval": SAMPLE_INTERVAL,
                 "boxes": [[[0, 0, 0], [8e-3, 4e-3, 4e-3]], [[0, 4e-3, 0], [8e-3, 10e-3, 4e-3]]]},
    "typeHeights": {"type": "particleTypeHeight", "interval": SAMPLE_INTERVAL},
}
THERMAL_MONITORS: dict[str, dict[str, object]] = {
    "typeHeights": {"type": "particleTypeHeight", "interval": SAMPLE_INTERVAL},
    "meanTemperature": {"type": "particleScalarMean", "interval": SAMPLE_INTERVAL, "field": "temperature"},
}
# Hot beads (small heat capacity: tau = m c_p / (h A) ~ 20 ms) adsorbing CO2 with the
# fast law of the adsorption check: both per-particle fields change within the run.
THERMAL = thermal.ThermalSetup(t_gas=300.0, t_particle=400.0, cp_particle=10.0, kappa=0.0259,
                               species_mass_fraction=thermal._co2_mass_fraction(0.4),
                               law=thermal.FAST_LAW)
# The resumed LIGGGHTS dumps its per-particle state at its first setup (the restart
# step is a multiple of the dump interval): the values it actually continues with.
# (dem/state_1_<step>.txt; the first attempt writes state_0_* files beside them).
STATE_DUMP = (f"dump state all custom {DEM_STEPS_PER_WRITE} dem/state_${{restarted}}_*.txt "
              "id f_temperature f_loading\n"
              'dump_modify state format "%d %.17g %.17g"\n')


def _gas_folder(folder: Path, ranks: int) -> Path:
    return write_run_folder(folder, _bed(ranks, GAS_MONITORS), folder.name)


def _thermal_folder(folder: Path, ranks: int) -> Path:
    folder = thermal.write_thermal_folder(folder, _bed(ranks, THERMAL_MONITORS), THERMAL, folder.name)
    with open(folder / "in.liggghts", "a") as f:
        f.write(STATE_DUMP)
    return folder


def _task(run_dir: Path) -> list[str]:
    return [sys.executable, "-m", "harness.execution.task", str(run_dir)]


def _run_task(run_dir: Path) -> None:
    proc = subprocess.run(_task(run_dir), cwd=REPO_ROOT, capture_output=True, text=True, timeout=400)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def _processes_in(run_dir: Path) -> dict[int, str]:
    """pid -> command name of every live process working in the run folder: mpirun
    and the solver ranks (which mpirun puts in a process group of their own, so a
    kill of the task's group alone would leave them running)."""
    found = {}
    for proc_dir in Path("/proc").glob("[0-9]*"):
        try:
            if Path(os.readlink(proc_dir / "cwd")) != run_dir.resolve():
                continue
            stat = (proc_dir / "stat").read_text()
        except OSError:
            continue
        if stat.rsplit(")", 1)[1].split()[0] != "Z":
            found[int(proc_dir.name)] = stat.split("(", 1)[1].rsplit(")", 1)[0]
    return found


def _sigkill(pids: list[int]) -> None:
    for pid in pids:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass


def _kill_when(run_dir: Path, ready: Callable[[Path], bool], what: str, poll_s: float,
               solver: str) -> None:
    """Run the task and SIGKILL it, mpirun and both solver ranks as soon as
    ``ready(run_dir)`` holds."""
    proc = subprocess.Popen(_task(run_dir), cwd=REPO_ROOT, start_new_session=True,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 400
    known: dict[int, str] = {}
    last_scan = 0.0
    try:
        while not ready(run_dir):
            assert proc.poll() is None, f"the run ended before {what}"
            assert time.monotonic() < deadline, f"never reached {what}"
            if list(known.values()).count(solver) < 2 and time.monotonic() - last_scan > 0.2:
                known = _processes_in(run_dir)  # known in advance: the kill is immediate
                last_scan = time.monotonic()
            time.sleep(poll_s)
    finally:
        _sigkill(sorted(known, key=lambda pid: known[pid] != solver))  # the ranks first
        _sigkill([proc.pid])
        late = _processes_in(run_dir)  # started after the last scan
        _sigkill(list(late))
        proc.wait()
    killed = {**known, **late}
    assert list(killed.values()).count(solver) == 2, killed  # it was killed while solving
    for _ in range(200):
        if not _processes_in(run_dir):
            break
        time.sleep(0.05)
    assert not _processes_in(run_dir), _processes_in(run_dir)


def _sample_times(run_dir: Path, name: str) -> list[float]:
    path = run_dir / "monitors" / f"{name}.csv"
    if not path.is_file():
        return []
    times = []
    for line in path.read_text().splitlines()[1:]:
        try:
            times.append(float(line.split(",", 1)[0]))
        except ValueError:
            pass
    return times


def _mid_interval(run_dir: Path) -> bool:
    """A resumable write and samples more than 0.4 write intervals past it."""
    written = latest_written_time(run_dir)
    last = max(_sample_times(run_dir, "typeHeights"), default=0.0)
    return written >= WRITE_INTERVAL - 1e-12 and written + 0.4 * WRITE_INTERVAL < last < END_TIME - WRITE_INTERVAL


def _restart_of(name: str) -> Callable[[Path], bool]:
    return lambda run_dir: (run_dir / "dem/restart" / f"{name}.restart").is_file()


def _as_killed_between_writes(run_dir: Path, name: str) -> str:
    """Lay down the state a kill between the DEM restart and the gas folder leaves
    at time ``name``: the restart present, no gas folder on any rank. Returns what
    the real kill had left (for the message)."""
    [t] = [t for t in written_times(run_dir) if t.name == name]
    seen = f"restart {t.restart}, gas folders {t.gas_folders}/{t.n_roots}, complete {t.gas_complete}"
    for root in gas_roots(run_dir):
        shutil.rmtree(root / name, ignore_errors=True)
    for later in written_times(run_dir):
        if later.value > t.value:  # the solver went on before the kill landed
            for root in gas_roots(run_dir):
                shutil.rmtree(root / later.name, ignore_errors=True)
            (run_dir / "dem/restart" / f"{later.name}.restart").unlink(missing_ok=True)
    return seen


def _assert_same_monitors(resumed: Path, reference: Path, names: list[str]) -> None:
    for name in names:
        got = pd.read_csv(resumed / "monitors" / f"{name}.csv")
        want = pd.read_csv(reference / "monitors" / f"{name}.csv")
        assert list(got.columns) == list(want.columns), name
        n_samples = round(END_TIME / SAMPLE_INTERVAL)
        assert len(want) == n_samples, (name, len(want))
        np.testing.assert_allclose(got["time"], want["time"], rtol=0, atol=1e-12, err_msg=name)
        np.testing.assert_allclose(got.to_numpy(float), want.to_numpy(float), rtol=RESUME_RTOL,
                                   atol=RESUME_ATOL, equal_nan=True, err_msg=name)


def _resume_log_notes(run_dir: Path, solver: str) -> str:
    return (run_dir / f"log.{solver}").read_text(errors="replace")


# --- cfdDemFoam on 2 ranks ---------------------------------------------------------------


@pytest.fixture(scope="module")
def gas_reference(tmp_path_factory: pytest.TempPathFactory) -> Path:
    require_built("cfdDemFoam")
    folder = _gas_folder(tmp_path_factory.mktemp("gas") / "reference", 2)
    _run_task(folder)
    return folder


@_needs("cfdDemFoam")
@pytest.mark.timeout(900)
def test_cfdDemFoam_2_ranks_sigkill_mid_run_then_resume(gas_reference: Path, tmp_path: Path) -> None:
    run_dir = _gas_folder(tmp_path / "killed", 2)
    _kill_when(run_dir, _mid_interval, "a point between two writes", 0.005, "cfdDemFoam")
    restart = latest_written_time(run_dir)
    assert max(_sample_times(run_dir, "typeHeights")) > restart  # rows resume must cut
    _run_task(run_dir)
    state = load_run_state(run_dir)
    assert (state.state, state.attempts) == ("finished", 2)
    log = _resume_log_notes(run_dir, "cfdDemFoam")
    assert f'restart "dem/restart/{restart:g}.restart"' in log
    _assert_same_monitors(run_dir, gas_reference, list(GAS_MONITORS))


@_needs("cfdDemFoam")
@pytest.mark.timeout(900)
def test_cfdDemFoam_2_ranks_sigkill_at_a_write_then_resume(gas_reference: Path, tmp_path: Path) -> None:
    run_dir = _gas_folder(tmp_path / "killed", 2)
    _kill_when(run_dir, _restart_of("0.002"), "the restart of t = 0.002", 0.0005, "cfdDemFoam")
    seen = _as_killed_between_writes(run_dir, "0.002")
    assert latest_written_time(run_dir) == pytest.approx(0.001), seen
    _run_task(run_dir)
    log = _resume_log_notes(run_dir, "cfdDemFoam")
    assert ("// harness: resume: time 0.002 is incomplete (restart present, gas folder on 0/2 "
            "rank(s), complete on 0): removed dem/restart/0.002.restart; resuming from 0.001") in log, seen
    assert 'restart "dem/restart/0.001.restart"' in log
    assert "FOAM FATAL" not in log
    _assert_same_monitors(run_dir, gas_reference, list(GAS_MONITORS))


@_needs("cfdDemFoam")
@pytest.mark.timeout(900)
def test_cfdDemFoam_gas_folder_without_restart_is_discarded(gas_reference: Path, tmp_path: Path) -> None:
    """The state the former write order (gas folder first) left after a kill between
    the two writes: the latest gas folder complete, its restart missing. Before, the
    solver started from it and stopped with a fatal error ("no LIGGGHTS restart
    file"); now the harness drops it and resumes from the time before."""
    run_dir = tmp_path / "old_order"
    shutil.copytree(gas_reference, run_dir)
    for name in ("0.004",):  # what the kill at 0.003 had not written yet
        for root in gas_roots(run_dir):
            shutil.rmtree(root / name)
        (run_dir / "dem/restart" / f"{name}.restart").unlink()
    (run_dir / "dem/restart/0.003.restart").unlink()
    state = (run_dir / "harness-run.json").read_text().replace('"finished"', '"failed"')
    (run_dir / "harness-run.json").write_text(state)
    assert latest_written_time(run_dir) == pytest.approx(0.002)
    _run_task(run_dir)
    log = _resume_log_notes(run_dir, "cfdDemFoam")
    assert ("// harness: resume: time 0.003 is incomplete (restart missing, gas folder on 2/2 rank(s), "
            "complete on 2): removed processor0/0.003, processor1/0.003; resuming from 0.002") in log
    assert 'restart "dem/restart/0.002.restart"' in log and "FOAM FATAL" not in log
    _assert_same_monitors(run_dir, gas_reference, list(GAS_MONITORS))


# --- cfdDemRhoFoam: temperature and loading across a restart; 1 vs 2 ranks ----------------


@pytest.fixture(scope="module")
def thermal_reference(tmp_path_factory: pytest.TempPathFactory) -> dict[int, Path]:
    """The uninterrupted thermal bed on 1 and 2 ranks."""
    require_built("cfdDemRhoFoam")
    runs = {}
    for ranks in (1, 2):
        folder = _thermal_folder(tmp_path_factory.mktemp("thermal") / f"reference_np{ranks}", ranks)
        _run_task(folder)
        runs[ranks] = folder
    return runs


def _read_dump(path: Path) -> pd.DataFrame:
    """A LIGGGHTS ``dump custom`` snapshot (id f_temperature f_loading), by id."""
    lines = path.read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS")) + 1
    rows = [[float(v) for v in line.split()] for line in lines[start:] if line.strip()]
    return pd.DataFrame(rows, columns=["id", "temperature", "loading"]).set_index("id").sort_index()


def _saved_particles(run_dir: Path, name: str, scratch: Path) -> pd.DataFrame:
    """Per-particle temperature and loading stored in dem/restart/<name>.restart, read
    back by LIGGGHTS alone (serial) with the run's own script."""
    scratch.mkdir(parents=True)
    shutil.copy(run_dir / "dem/restart" / f"{name}.restart", scratch / "saved.restart")
    run_script = (run_dir / "in.liggghts").read_text()
    # a scratch reader, not the run folder: its dump goes to saved_*; fail loudly if the run's dump moved
    assert "dem/state_" in run_script, "in.liggghts no longer dumps dem/state_*: update this reader"
    script = run_script.replace("dem/state_", "saved_") + "run 0\n"
    (scratch / "in.extract").write_text(script)
    shutil.copy(run_dir / "particles.data", scratch / "particles.data")
    cmd = ["liggghts", "-in", "in.extract", "-log", "log.extract", "-screen", "none",
           "-var", "px", "1", "-var", "py", "1", "-var", "pz", "1",
           "-var", "restart", "saved.restart", "-var", "restarted", "1"]
    proc = subprocess.run(cmd, cwd=scratch, env=foam_environment(), capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr + (scratch / "log.extract").read_text()
    [dump] = list(scratch.glob("saved_*.txt"))
    return _read_dump(dump)


@_needs("cfdDemRhoFoam")
@pytest.mark.timeout(1200)
def test_cfdDemRhoFoam_sigkill_at_a_write_keeps_temperature_and_loading(
        thermal_reference: dict[int, Path], tmp_path: Path) -> None:
    run_dir = _thermal_folder(tmp_path / "killed", 2)
    _kill_when(run_dir, _restart_of("0.003"), "the restart of t = 0.003", 0.0005, "cfdDemRhoFoam")
    seen = _as_killed_between_writes(run_dir, "0.003")
    assert latest_written_time(run_dir) == pytest.approx(0.002), seen
    saved = _saved_particles(run_dir, "0.002", tmp_path / "extract")
    before = pd.read_csv(run_dir / "monitors/thermal.csv")
    _run_task(run_dir)
    log = _resume_log_notes(run_dir, "cfdDemRhoFoam")
    assert "time 0.003 is incomplete (restart present, gas folder on 0/2" in log, seen
    assert 'restart "dem/restart/0.002.restart"' in log

    # Per particle: what the resumed LIGGGHTS continued with is what was saved.
    restored = _read_dump(run_dir / f"dem/state_1_{2 * DEM_STEPS_PER_WRITE}.txt")
    assert len(restored) == len(saved) == 75
    np.testing.assert_array_equal(restored.index, saved.index)
    np.testing.assert_allclose(restored["temperature"], saved["temperature"], rtol=1e-15)
    np.testing.assert_allclose(restored["loading"], saved["loading"], rtol=1e-15)
    # ... and it is the state the killed solver had at 0.002, not the initial one:
    # the bed means it logged at that time before the kill (after the DEM update).
    row = before[np.isclose(before["time"], 0.002, atol=1e-12, rtol=0)].iloc[0]
    assert saved["temperature"].mean() == pytest.approx(row["mean_particle_temperature"], rel=1e-12)
    assert saved["loading"].mean() == pytest.approx(row["mean_loading"], rel=1e-12)
    # changed since t = 0 (cooled by the gas, heated by the heat of adsorption)
    assert abs(saved["temperature"] - THERMAL.t_particle).min() > 1.0
    assert saved["loading"].min() > 0  # adsorbed since t = 0
    assert saved["temperature"].std() > 0  # per-particle values, not one bed value

    # The resumed run gives the uninterrupted run's samples and values.
    _assert_same_monitors(run_dir, thermal_reference[2], list(THERMAL_MONITORS))
    got = pd.read_csv(run_dir / "monitors/thermal.csv").drop_duplicates("time", keep="last")
    want = pd.read_csv(thermal_reference[2] / "monitors/thermal.csv")
    np.testing.assert_allclose(got["time"], want["time"], rtol=0, atol=1e-12)
    for column in ("mean_particle_temperature", "mean_loading", "particle_enthalpy"):
        np.testing.assert_allclose(got[column], want[column], rtol=RESUME_RTOL, err_msg=column)
    # The cumulative columns continue across the restart (uniform/runningTotals), not from 0.
    for column in ("heat_to_gas", "mass_adsorbed", "enthalpy_in", "enthalpy_out"):
        assert want[column].abs().iloc[-1] > 0, column
        np.testing.assert_allclose(got[column], want[column], rtol=RESUME_RTOL, err_msg=column)


# 1 vs 2 ranks. cfdDemFoam's decomposition check gives round-off (~1e-14) at this age;
# cfdDemRhoFoam does not: on this bed the heat exchanged in the FIRST gas step already
# differs by 3e-5 relative between 1 and 2 ranks (with the linear solvers at 1e-14,
# and with no particle centre on the processor boundary alike), so some term of the
# thermal coupling depends on the decomposition (test_..._first_step_heat below, at
# its measured limit; coupling/README.md "Known limits"). It is on the particle side, for particles
# whose satellites straddle the processor boundary: split in y instead (1 2 1, the
# boundary above the bed), the first step's heat agrees to 2e-8. Measured over the 4 ms: max relative
# difference 2.2e-5 of the mean particle temperature excess over the gas, 5.7e-5 of
# the mean loading, 1e-8 of the mean height. Stated tolerances, 3x above that and far
# below what a wrong parallel treatment gives (a particle's heat lost or counted twice
# at the processor boundary: 1/75 ~ 1e-2):
TEMPERATURE_RTOL = 1e-4  # mean particle temperature excess and mean loading
HEIGHT_RTOL = 1e-7  # mean particle height


@_needs("cfdDemRhoFoam")
@pytest.mark.timeout(1200)
def test_cfdDemRhoFoam_1_vs_2_ranks(thermal_reference: dict[int, Path]) -> None:
    one, two = (pd.read_csv(thermal_reference[n] / "monitors/thermal.csv") for n in (1, 2))
    assert len(one) == len(two) == round(END_TIME / 2.5e-4) + 1  # every gas step and t = 0
    np.testing.assert_allclose(two["time"], one["time"], rtol=0, atol=1e-12)
    excess_1 = one["mean_particle_temperature"] - THERMAL.t_gas
    excess_2 = two["mean_particle_temperature"] - THERMAL.t_gas
    assert abs(excess_1.iloc[-1] - excess_1.iloc[0]) > 1.0  # the curve compared is not flat
    np.testing.assert_allclose(excess_2, excess_1, rtol=TEMPERATURE_RTOL)
    assert one["mean_loading"].iloc[-1] > 0
    np.testing.assert_allclose(two["mean_loading"], one["mean_loading"], rtol=TEMPERATURE_RTOL)
    h1, h2 = (pd.read_csv(thermal_reference[n] / "monitors/typeHeights.csv") for n in (1, 2))
    assert (h1["n_1"] == 75).all() and (h2["n_1"] == 75).all()
    assert h1["ymean_1"].iloc[-1] < h1["ymean_1"].iloc[0] - 1e-5  # the bed fell (10 um >> round-off)
    np.testing.assert_allclose(h2["ymean_1"], h1["ymean_1"], rtol=HEIGHT_RTOL)
    assert math.isclose(float(h2["time"].iloc[-1]), END_TIME, abs_tol=1e-12)


# The first gas step's exchanged heat, 1 vs 2 ranks (2 1 1 grid, the processor boundary
# through the bed): 3e-5 relative, measured; a known limit (coupling/README.md "Known
# limits"), not round-off (1e-14 in cfdDemFoam), found on the particle side for particles
# whose deposition satellites straddle the processor boundary. Asserted at the limit
# that holds, 3x the measured figure, and far below a particle's heat lost or counted
# twice at the boundary (1/75 ~ 1e-2 on this 75-particle bed), so a real parallel
# defect still fails here.
FIRST_STEP_HEAT_RTOL = 1e-4


@_needs("cfdDemRhoFoam")
@pytest.mark.timeout(1200)
def test_cfdDemRhoFoam_1_vs_2_ranks_first_step_heat(thermal_reference: dict[int, Path]) -> None:
    one, two = (pd.read_csv(thermal_reference[n] / "monitors/thermal.csv") for n in (1, 2))
    heat_1, heat_2 = float(one["heat_to_gas"].iloc[1]), float(two["heat_to_gas"].iloc[1])
    assert abs(heat_1) > 0  # heat was exchanged in the first step: the ratio means something
    assert heat_2 == pytest.approx(heat_1, rel=FIRST_STEP_HEAT_RTOL, abs=0), (
        f"first-step heat 1 rank {heat_1!r}, 2 ranks {heat_2!r}: relative difference "
        f"{abs(heat_2 - heat_1) / abs(heat_1):.2e} > {FIRST_STEP_HEAT_RTOL:g} (known limit 3e-5, coupling/README.md)")
