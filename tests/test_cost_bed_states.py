"""Measured bed states (harness/cost/bed_states.py) on a real coupled run: the contact
pairs are LIGGGHTS's count, time-averaged, and the campaign folder is left as it was."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from harness.cost.bed_states import measure_campaign, restart_times, time_mean
from harness.cost.calibration_file import CostCalibration, read_calibration, write_calibration
from harness.cost.model import FALLBACK, Work, core_seconds, gas_steps
from harness.cost.workloads import count_contact_pairs, measure_workload, shortened
from harness.run_folder.generate import tier_runs
from harness.spec.derived import first_delta_t


def _files(folder: Path) -> dict[str, float]:
    return {str(p.relative_to(folder)): p.stat().st_mtime for p in folder.rglob("*")}


@pytest.mark.toolchain
@pytest.mark.timeout(900)
def test_bed_state_of_a_real_run(tmp_path: Path) -> None:
    (path, r) = next((p, r) for p, r in tier_runs("smoke", "patil") if r.run_id == "M75_U1.20")
    run = shortened(r, 0.03)
    campaign = tmp_path / "campaign"
    workload = measure_workload(campaign, path, run, lambda _msg: None)
    folder = campaign / "patil" / "M75_U1.20"
    before = _files(campaign)

    states = measure_campaign(campaign, FALLBACK, lambda _msg: None)

    assert _files(campaign) == before  # counted in a scratch folder: nothing written in the campaign
    state = states["smoke/patil/M75_U1.20"]
    # the same time mean of LIGGGHTS's own counts, recomputed here (the bed settles: pairs > 0)
    scratch = tmp_path / "count"
    scratch.mkdir()
    for name in ("in.liggghts", "particles.data", "dem"):
        (scratch / name).symlink_to(folder / name)
    samples = [(0.0, count_contact_pairs(scratch, None))] + [
        (t, count_contact_pairs(scratch, scratch / "dem" / "restart" / f.name)) for t, f in restart_times(folder)]
    assert samples[-1][1] > 0
    assert state.contact_pairs_per_particle == pytest.approx(time_mean(samples, 0.03) / run.n_particles, rel=1e-12)
    # the velocity factor reproduces the run's gas steps (or the step was held by maxDeltaT)
    timing = json.loads((folder / "timing.json").read_text())
    if state.courant_velocity_factor is not None:
        u = state.courant_velocity_factor * max(v for _, v in run.inlet_schedule)
        dt = 0.9 * run.min_cell_size / u
        assert abs(gas_steps(0.03, first_delta_t(run), min(dt, run.max_delta_t)) - timing["n_gas_steps"]) <= 1
    # priced with its bed state at its own steps, the run has its measured DEM share
    work = Work(run.spec.solver, 1, run.n_particles, run.n_cells, timing["n_dem_steps"], timing["n_gas_steps"],
                contact_pairs=state.contact_pairs_per_particle * run.n_particles, dem_work_factor=state.dem_work_factor)
    model = core_seconds(FALLBACK, work)
    assert model["dem"] / (model["gas"] + model["coupling"]) == pytest.approx(
        timing["dem_s"] / (timing["gas_s"] + timing["coupling_s"]), rel=1e-9)
    assert state.end_time == 0.03 and state.n_particles == run.n_particles and state.source == str(folder.resolve())

    # `harness calibrate --bed-states-only` adds the state to a calibration and keeps its coefficients
    cal_file = tmp_path / "cal.json"
    write_calibration(cal_file, CostCalibration(
        host="h", date="2026-12-16T18:00:00+00:00", commit="abc", cores=2, load_average_1min=[0.0, 0.0],
        measured="one workload twice", workloads=[workload, workload], coefficients=FALLBACK,
        bed_states={"nightly/muller/U0.6": state}))
    assert _calibrate("--bed-states-only", "--out", str(cal_file), "--bed-states-from", str(campaign)) == 0
    updated = read_calibration(cal_file)
    assert updated.coefficients == FALLBACK and set(updated.bed_states) == {"nightly/muller/U0.6", "smoke/patil/M75_U1.20"}
    assert updated.bed_states["smoke/patil/M75_U1.20"] == state
    assert _files(campaign) == before


def _calibrate(*argv: str) -> int:
    import argparse

    from harness.commands import calibrate

    parser = argparse.ArgumentParser()
    calibrate.add_arguments(parser)
    return calibrate.run(parser.parse_args(list(argv)))


def test_bed_states_only_needs_a_calibration_and_a_campaign(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert _calibrate("--bed-states-only", "--out", str(tmp_path / "cal.json")) == 2
    assert "--bed-states-only needs --bed-states-from" in capsys.readouterr().err
    assert _calibrate("--bed-states-only", "--out", str(tmp_path / "cal.json"), "--bed-states-from", str(tmp_path)) == 2
    assert "no calibration to add bed states to" in capsys.readouterr().err


@pytest.mark.toolchain
@pytest.mark.timeout(900)
def test_a_workload_is_timed_beside_a_companion_copy_whose_cpu_is_not_counted(tmp_path: Path) -> None:
    (path, r) = next((p, r) for p, r in tier_runs("smoke", "li_janssen") if r.run_id == "Y0.4")
    run = shortened(r, 0.03)
    m = measure_workload(tmp_path, path, run, lambda _msg: None, companions=1)
    primary = tmp_path / "li_janssen" / "Y0.4"
    companion = tmp_path / "li_janssen" / "Y0.4.companion0"
    mine, theirs = (json.loads((f / "timing.json").read_text()) for f in (primary, companion))
    assert theirs["n_dem_steps"] == mine["n_dem_steps"] == m.n_dem_steps  # the same work, run to its end
    # one single-threaded solver (and blockMesh) was counted: never more CPU than wall;
    # with the companion's CPU added it would be about twice the wall on a free 2-core machine
    assert m.cpu_s is not None and m.cpu_s <= 1.05 * m.wall_s
    assert not (primary / "in.count_contacts").exists()  # contacts counted in a scratch folder
