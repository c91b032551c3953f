"""Unit tests of the cost model (harness/cost_model.py) and its calibration file
(harness/cost_calibration.py) on synthetic timing splits: pure functions, no solver."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest

from harness.cost_calibration import CostCalibration, CostCalibrationError, choose_cost_model, read_calibration, write_calibration
from harness.cost_model import (FALLBACK, CostCoefficients, MeasuredWorkload, Work, courant_factor, fit, gas_steps,
                                predicted_core_s, predicted_wall_s)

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
