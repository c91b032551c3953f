"""Unit tests of the cost model (harness/cost/model.py) and its calibration file
(harness/cost/calibration_file.py) on synthetic timing splits: pure functions, no solver."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest

from harness.cost.calibration_file import CostCalibration, CostCalibrationError, choose_cost_model, read_calibration, write_calibration
from harness.cost.model import (FALLBACK, BedState, CostCoefficients, MeasuredWorkload, Work, courant_factor, fit, gas_steps,
                                bed_state_for, predicted_core_s, predicted_wall_s)

TRUE = CostCoefficients(
    dem_s_per_particle_step=8e-8, dem_s_per_pair_step=3e-8, contact_pairs_per_particle=1.0,
    gas_s_per_cell_step={"cfdDemFoam": 1.0e-5, "cfdDemRhoFoam": 1.4e-5},
    coupling_s_per_cell_step=1.5e-6, coupling_s_per_particle_step=2e-6, startup_s=1.8,
    courant_velocity_factor=2.0,
)


def synthetic(name: str, solver: str, n: int, cells: int, pairs: float, inlet: float, c: CostCoefficients = TRUE,
              np_: int = 1, end_time: float = 0.05, max_dt: float = 8.3e-4, dx: float = 1.4e-3) -> MeasuredWorkload:
    """A workload whose timing split is exactly what coefficients c give (gas steps
    from the Courant limit at c.courant_velocity_factor x inlet)."""
    dt_lim = min(max_dt, 0.9 * dx / (c.courant_velocity_factor * inlet))
    n_gas = gas_steps(end_time, 1e-4, dt_lim)
    n_dem = round(end_time / 3.125e-6)
    w = Work(solver, np_, n, cells, n_dem, n_gas, pairs)
    dem = n_dem * (c.dem_s_per_particle_step * n + c.dem_s_per_pair_step * pairs) / np_
    gas = n_gas * cells * c.gas_coefficient(solver) / np_
    cpl = n_gas * (c.coupling_s_per_cell_step * cells + c.coupling_s_per_particle_step * n) / np_
    assert predicted_wall_s(c, w) == pytest.approx(c.startup_s + dem + gas + cpl)
    return MeasuredWorkload(
        name=name, solver=solver, np=np_, n_particles=n, n_cells=cells, n_dem_steps=n_dem, n_gas_steps=n_gas,
        contact_pairs=pairs, dem_s=dem, gas_s=gas, coupling_s=cpl, io_s=0.1, wall_s=c.startup_s + dem + gas + cpl,
        end_time=end_time, first_delta_t=1e-4, max_delta_t=max_dt, min_cell_size=dx, inlet_velocity=inlet,
        max_courant=0.9)


def workloads() -> list[MeasuredWorkload]:
    return [
        synthetic("a", "cfdDemFoam", 1568, 8192, 40, 0.9),
        synthetic("b", "cfdDemFoam", 3160, 3200, 2500, 1.5),
        synthetic("c", "cfdDemRhoFoam", 3276, 40000, 3000, 1.2),
        synthetic("d", "cfdDemRhoFoam", 720, 5040, 300, 1.2),
    ]


def test_fit_recovers_the_coefficients_of_synthetic_splits() -> None:
    c = fit(workloads())
    assert c.dem_s_per_particle_step == pytest.approx(TRUE.dem_s_per_particle_step, rel=1e-6)
    assert c.dem_s_per_pair_step == pytest.approx(TRUE.dem_s_per_pair_step, rel=1e-6)
    assert c.gas_s_per_cell_step == pytest.approx(TRUE.gas_s_per_cell_step, rel=1e-9)
    assert c.coupling_s_per_cell_step == pytest.approx(TRUE.coupling_s_per_cell_step, rel=1e-6)
    assert c.coupling_s_per_particle_step == pytest.approx(TRUE.coupling_s_per_particle_step, rel=1e-6)
    assert c.startup_s == pytest.approx(TRUE.startup_s, rel=1e-9)
    # a and d are held by maxDeltaT (no information); b and c are Courant-limited
    assert c.courant_velocity_factor == pytest.approx(2.0, rel=0.05)


def test_fit_of_a_two_rank_split_counts_core_seconds() -> None:
    two = [synthetic(m.name, m.solver, m.n_particles, m.n_cells, m.contact_pairs, m.inlet_velocity, np_=2)
           for m in workloads()]
    c = fit(two)
    assert c.gas_s_per_cell_step["cfdDemFoam"] == pytest.approx(1.0e-5, rel=1e-9)
    assert c.dem_s_per_particle_step == pytest.approx(8e-8, rel=1e-6)


def test_fit_never_gives_a_negative_coefficient() -> None:
    """Pairs that explain nothing (DEM time exactly per particle) give 0 per pair, not < 0."""
    c0 = TRUE.model_copy(update={"dem_s_per_pair_step": 0.0})
    ws = [synthetic("a", "cfdDemFoam", 1000, 4000, 10, 0.9, c0), synthetic("b", "cfdDemFoam", 2000, 4000, 3000, 0.9, c0)]
    ws[1] = ws[1].model_copy(update={"dem_s": ws[1].dem_s * 0.9})  # fewer seconds with more pairs
    c = fit(ws)
    assert c.dem_s_per_pair_step == 0.0 and c.dem_s_per_particle_step > 0


def test_fit_needs_two_workloads() -> None:
    with pytest.raises(ValueError, match="two workloads"):
        fit(workloads()[:1])


def test_gas_steps_ramp_then_constant() -> None:
    # OpenFOAM's step grows x1.2 from 1e-4: 12 steps reach the 8.33e-4 cap (1e-4 x 1.2^12 > 8.33e-4)
    ramp = 1e-4 * (1.2**12 - 1) / 0.2
    assert gas_steps(0.05, 1e-4, 0.05 / 60) == 12 + math.ceil((0.05 - ramp) / (0.05 / 60))
    assert gas_steps(1.0, 1e-3, 1e-3) == 1000  # no ramp when deltaT starts at the limit
    assert gas_steps(2e-4, 1e-4, 1e-3) == 2  # ends inside the ramp: 1e-4 + 1.2e-4 > 2e-4


def test_courant_factor_none_when_held_by_max_delta_t() -> None:
    m = synthetic("a", "cfdDemFoam", 1568, 8192, 40, 0.9)  # 0.9 dx / (2 x 0.9) = 7e-4 < 8.3e-4: Courant
    assert courant_factor(m) == pytest.approx(2.0, rel=0.05)
    held = synthetic("a", "cfdDemFoam", 1568, 8192, 40, 0.1)
    assert courant_factor(held) is None


def test_wall_time_divides_core_seconds_over_ranks() -> None:
    w1 = Work("cfdDemFoam", 1, 9144, 32768, 2.56e6, 25046)
    w2 = Work("cfdDemFoam", 2, 9144, 32768, 2.56e6, 25046)
    assert predicted_wall_s(TRUE, w2) - TRUE.startup_s == pytest.approx((predicted_wall_s(TRUE, w1) - TRUE.startup_s) / 2)
    # packing estimate: 1 pair per particle when the run gives none
    assert predicted_core_s(TRUE, w1) == pytest.approx(
        predicted_core_s(TRUE, Work("cfdDemFoam", 1, 9144, 32768, 2.56e6, 25046, contact_pairs=9144.0)))


def test_fallback_is_the_old_planning_figure() -> None:
    w = Work("cfdDemFoam", 1, 1000, 2000, 16000, 100)
    assert predicted_core_s(FALLBACK, w) == pytest.approx(6e-7 * 1000 * 16000 + 2e-6 * 2000 * 100)


def _calibration() -> CostCalibration:
    return CostCalibration(host="h", date="2026-12-16T18:00:00+00:00", commit="abc", cores=2,
                           load_average_1min=[1.0, 2.0], measured="synthetic", workloads=workloads(),
                           coefficients=fit(workloads()))


def test_calibration_file_round_trip_and_choice(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "cal.json"
    write_calibration(path, _calibration())
    assert read_calibration(path) == _calibration()
    choice = choose_cost_model(path)
    assert choice.path == path and choice.host == "h" and "2026-12-16" in choice.describe()
    monkeypatch.delenv("HARNESS_COST_CALIBRATION", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "empty"))
    fallback = choose_cost_model()
    assert fallback.path is None and fallback.coefficients == FALLBACK and "fallback" in fallback.describe()


def test_bad_calibration_file_is_a_clear_error(tmp_path: Path) -> None:
    path = tmp_path / "cal.json"
    data = json.loads(_calibration().model_dump_json(by_alias=True))
    data["coefficients"]["dem_s_per_pair_step"] = -1.0
    path.write_text(json.dumps(data))
    with pytest.raises(CostCalibrationError, match=r"cal.json: coefficients.dem_s_per_pair_step: .*greater than or equal to 0"):
        read_calibration(path)
    path.write_text("{not json")
    with pytest.raises(CostCalibrationError, match="not a JSON file"):
        read_calibration(path)
    with pytest.raises(CostCalibrationError, match="no such file"):
        choose_cost_model(tmp_path / "missing.json")


def _cases(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    import argparse

    from harness.commands import cases

    parser = argparse.ArgumentParser()
    cases.add_arguments(parser)
    code = cases.run(parser.parse_args(list(argv)))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_cases_says_which_calibration_priced_the_runs(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                      monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "cal.json"
    write_calibration(path, _calibration())
    code, out, _ = _cases(capsys, "--tier", "nightly", "--np", "2", "--cost-calibration", str(path))
    assert code == 0 and f"cost model: calibration {path} (host h, 2026-12-16T18:00:00+00:00)" in out
    calibrated = float(re.search(r"estimated (\d+) core-seconds", out).group(1))
    monkeypatch.delenv("HARNESS_COST_CALIBRATION", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "empty"))
    code, out, _ = _cases(capsys, "--tier", "nightly")
    assert code == 0 and "no cost calibration: fallback planning figures 6e-7" in out
    assert float(re.search(r"estimated (\d+) core-seconds", out).group(1)) != calibrated
    path.write_text('{"schema": 1}')
    code, _, err = _cases(capsys, "--tier", "nightly", "--cost-calibration", str(path))
    assert code == 2 and "cal.json: host: Field required" in err


# --- measured bed states ------------------------------------------------------------------

def _state(pairs: float, end: float, factor: float | None = 2.5) -> BedState:
    return BedState(contact_pairs_per_particle=pairs, courant_velocity_factor=factor, end_time=end, source="x")


def test_bed_state_lookup_same_run_then_condition_closest_length() -> None:
    states = {"smoke/patil/M75_U1.20": _state(0.8, 0.05), "nightly/patil/M75_U1.20": _state(2.4, 0.75),
              "nightly/goldschmidt/X1_0.25_seed1": _state(2.3, 3.1)}
    # the nightly run is priced by the nightly bed, the smoke run by the smoke bed
    assert bed_state_for(states, "patil", "M75_U1.20", "M75_U1.20", 0.75)[0] == "nightly/patil/M75_U1.20"
    assert bed_state_for(states, "patil", "M75_U1.20", "M75_U1.20", 0.05)[0] == "smoke/patil/M75_U1.20"
    # a release run 40x longer than the nightly one: the nightly bed (developed); a run
    # 15x shorter than it (and than no smoke bed): none
    assert bed_state_for(states, "patil", "M75_U1.20", "M75_U1.20", 30.0)[0] == "nightly/patil/M75_U1.20"
    del states["smoke/patil/M75_U1.20"]
    assert bed_state_for(states, "patil", "M75_U1.20", "M75_U1.20", 0.05) is None
    # another seed of the same condition; not another condition, not another case
    assert bed_state_for(states, "goldschmidt", "X1_0.25_seed3", "X1_0.25", 20.0)[0] == "nightly/goldschmidt/X1_0.25_seed1"
    assert bed_state_for(states, "goldschmidt", "X1_0.75_seed1", "X1_0.75", 3.1) is None
    assert bed_state_for(states, "muller", "M75_U1.20", "M75_U1.20", 0.75) is None
    # the same bed first: a full-bed run is priced by a full-bed state before a closer-length reduced one
    states = {"nightly/muller/U0.9": _state(0.6, 2.75).model_copy(update={"n_particles": 1568}),
              "validation/muller/U0.9": _state(1.0, 8.0).model_copy(update={"n_particles": 9144})}
    assert bed_state_for(states, "muller", "U0.9", "U0.9", 2.75, 9144)[0] == "validation/muller/U0.9"
    assert bed_state_for(states, "muller", "U0.9", "U0.9", 2.75, 1568)[0] == "nightly/muller/U0.9"
    assert bed_state_for(states, "muller", "U0.9", "U0.9", 2.75)[0] == "nightly/muller/U0.9"


def test_measured_bed_state_prices_the_pairs_and_the_gas_step() -> None:
    from harness.spec.derived import estimated_cfd_steps, run_work
    from harness.run_folder.generate import tier_runs

    (r,) = [r for _, r in tier_runs("nightly", "patil") if r.run_id == "M75_U1.20"]
    packing = run_work(r, 1, TRUE)
    assert packing.contact_pairs is None  # the packing estimate, TRUE.contact_pairs_per_particle x N
    dense = run_work(r, 1, TRUE, _state(2.4, r.end_time, factor=None))
    assert dense.contact_pairs == pytest.approx(2.4 * r.n_particles)
    assert dense.n_gas_steps == packing.n_gas_steps  # no factor measured: the calibration's
    extra_dem = predicted_core_s(TRUE, dense) - predicted_core_s(TRUE, packing)
    assert extra_dem == pytest.approx(TRUE.dem_s_per_pair_step * (2.4 - 1.0) * r.n_particles * packing.n_dem_steps)
    # a slower bed (smaller velocity factor) takes fewer, longer gas steps, as gas_steps says
    slow = estimated_cfd_steps(r, TRUE, _state(1.0, r.end_time, factor=1.5))
    assert slow < packing.n_gas_steps
    dt = min(r.max_delta_t, 0.9 * r.min_cell_size / (1.5 * max(u for _, u in r.inlet_schedule)))
    assert slow == gas_steps(r.end_time, min(r.max_delta_t, 32 * r.contact.dem_timestep), dt)


def test_a_shallower_beds_velocity_factor_is_scaled_to_the_deeper_bed() -> None:
    """Issue 20: the full Patil bed (57,876 particles) stepped at a velocity factor of 5.74,
    its 3,276-particle nightly bed at 2.04; a bed state of another bed is carried over
    with the bubble-speed depth exponent 0.4 (Darton et al. 1977), not used as it is."""
    from harness.cost.model import BUBBLE_SPEED_DEPTH_EXPONENT, scaled_velocity_factor
    from harness.spec.derived import estimated_cfd_steps
    from harness.run_folder.generate import tier_runs

    assert BUBBLE_SPEED_DEPTH_EXPONENT == 0.4
    assert scaled_velocity_factor(2.04, 3276, 3276) == 2.04  # the same bed: as measured
    assert scaled_velocity_factor(2.04, None, 57876) == 2.04  # count unknown: as measured
    assert scaled_velocity_factor(2.04, 3276, 57876) == pytest.approx(2.04 * (57876 / 3276) ** 0.4)
    assert scaled_velocity_factor(2.0, 1000, 10_000) == pytest.approx(2.0 * 10 ** 0.4)
    assert scaled_velocity_factor(2.0, 10_000, 1000) == pytest.approx(2.0 / 10 ** 0.4)  # and back

    (full,) = [r for _, r in tier_runs("validation", "patil") if r.run_id == "M75_U1.20"]
    same = _state(2.0, full.end_time, factor=2.04)
    same = same.model_copy(update={"n_particles": full.n_particles})
    reduced = same.model_copy(update={"n_particles": 3276})
    steps_same, steps_reduced = estimated_cfd_steps(full, TRUE, same), estimated_cfd_steps(full, TRUE, reduced)
    # Courant-limited through the run: steps go with the factor
    assert steps_reduced / steps_same == pytest.approx((57876 / 3276) ** 0.4, rel=0.01)


def test_velocity_factor_inverts_the_gas_steps() -> None:
    from harness.cost.model import velocity_factor

    steps = gas_steps(0.75, 1e-5, 0.9 * 1e-3 / (2.2 * 1.34))
    assert velocity_factor(steps, 0.75, 1e-5, 5e-4, 1e-3, 1.34, 0.0, 0.9) == pytest.approx(2.2, rel=1e-3)
    assert velocity_factor(steps, 0.75, 1e-5, 5e-4, 1e-3, 1.34, 60.0, 0.9) is None  # a jet sets the step


def test_time_mean_of_contact_counts() -> None:
    from harness.cost.bed_states import evenly_spread, time_mean

    # 0 -> 100 linearly over [0, 1], then 100 held to 2: (50 + 100) / 2
    assert time_mean([(0.0, 0.0), (1.0, 100.0)], 2.0) == pytest.approx(75.0)
    assert time_mean([(0.0, 10.0)], 1.0) == 10.0
    items = [(float(k), Path(f"{k}.restart")) for k in range(1, 31)]
    picked = evenly_spread(items, 8)
    assert len(picked) == 8 and picked[-1] == items[-1] and len({t for t, _ in picked}) == 8


def test_bed_states_round_trip_and_say_where_they_came_from(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "cal.json"
    cal = _calibration().model_copy(update={"bed_states": {"nightly/patil/M75_U1.20": _state(2.4, 0.75)}})
    write_calibration(path, cal)
    assert read_calibration(path) == cal
    choice = choose_cost_model(path)
    assert "measured bed states of 1 runs" in choice.describe()
    assert choice.to_json("nightly/patil/M75_U1.20")["bed_state"] == "nightly/patil/M75_U1.20"
    code, out, _ = _cases(capsys, "--tier", "nightly", "--case", "patil", "--cost-calibration", str(path))
    lines = {line.split()[1]: line for line in out.splitlines() if line.startswith("patil ")}
    assert code == 0 and "nightly/patil/M75_U1.20" in lines["M75_U1.20"] and "packing estimate" in lines["M75_U1.54"]


def test_dem_work_factor_is_the_dem_share_over_the_model_and_cancels_the_load() -> None:
    from dataclasses import replace

    from harness.cost.bed_states import dem_work_factor
    from harness.spec.derived import run_work
    from harness.cost.model import core_seconds
    from harness.run_folder.generate import tier_runs

    (r,) = [r for _, r in tier_runs("nightly", "link") if r.run_id == "B2"]
    steps = {"np": 1, "n_dem_steps": 1.1e6, "n_gas_steps": 9000.0}
    model = core_seconds(TRUE, Work("cfdDemFoam", 1, r.n_particles, r.n_cells, 1.1e6, 9000.0, contact_pairs=40.0))
    # a bed with 2.7x the model's DEM work, measured on an idle machine and at load 3
    for load in (1.0, 3.0):
        timing = {**steps, "dem_s": 2.7 * model["dem"] * load, "gas_s": model["gas"] * load,
                  "coupling_s": model["coupling"] * load}
        assert dem_work_factor(TRUE, r, timing, 40.0) == pytest.approx(2.7)
    priced = run_work(r, 1, TRUE, BedState(contact_pairs_per_particle=40.0 / r.n_particles, dem_work_factor=2.7,
                                            end_time=r.end_time, source="x"))
    assert core_seconds(TRUE, priced)["dem"] == pytest.approx(2.7 * core_seconds(TRUE, replace(priced, dem_work_factor=1.0))["dem"])


def test_a_bed_state_without_dem_work_factor_prices_it_as_one() -> None:
    from harness.spec.derived import run_work
    from harness.run_folder.generate import tier_runs

    (r,) = [r for _, r in tier_runs("validation", "muller") if r.run_id == "U0.9"]
    unmeasured = BedState(contact_pairs_per_particle=0.05, courant_velocity_factor=3.9, dem_work_factor=None,
                          end_time=8.0, n_particles=r.n_particles, source="x")
    assert run_work(r, 2, TRUE, unmeasured).dem_work_factor == 1.0
