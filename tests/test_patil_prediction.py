"""The Patil blind prediction's statistics (issue 20): a validation-tier run folder of the
thermal bed gives the mean particle temperature's batch means with a 95 % band, the gas
outlet temperature and the energy balance from thermal.csv; with no data file there is
no experiment block, and a user's CSV (time in s, temperature in K or degrees C, the unit
in the header) brings the comparison in K without a code change."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from contracts.run_manifest import RunManifest, write_run_manifest
from postproc.run_results import run_results

PROTOCOL = {"method": "curve", "discard": 0.0, "batch_length": 0.8, "n_batches": 10}
T_GAS_IN = 293.15
TAU = 40.0  # s, bed cooling time constant of the synthetic curve


def bed_temperature(t: np.ndarray) -> np.ndarray:
    return T_GAS_IN + 70.0 * np.exp(-t / TAU)


def write_csv(path: Path, header: list[str], columns: list[np.ndarray]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    rows = np.column_stack(columns)
    path.write_text(",".join(header) + "\n" + "".join(",".join(f"{v:.12g}" for v in r) + "\n" for r in rows))


def patil_validation_run(root: Path) -> Path:
    """A run folder as cfdDemRhoFoam leaves it: the meanTemperature monitor at 20 Hz and
    thermal.csv with a balance that closes up to a 0.25 J gap in the gas (made on purpose)."""
    folder = root / "patil" / "M75_U1.20"
    rng = np.random.default_rng(3)
    t = np.arange(0.0, 8.0 + 1e-9, 0.05)
    temperature = bed_temperature(t) + rng.normal(0.0, 0.01, len(t))
    write_csv(folder / "monitors" / "meanTemperature.csv", ["time", "n", "mean_temperature"],
              [t, np.full_like(t, 57876.0), temperature])
    heat_capacity = 0.0758 * 840.0  # J/K of the 75 g bed
    particle_enthalpy = heat_capacity * (temperature - 298.15)
    given = particle_enthalpy[0] - particle_enthalpy  # cumulative heat given by the particles
    walls = -0.02 * given  # heat_from_walls: the walls take 2 % of it
    gas_enthalpy = 0.5 + 0.05 * given
    enthalpy_in = 1.43 * t
    enthalpy_out = enthalpy_in + given - 0.05 * given - 0.02 * given - 0.25 * (t / t[-1])  # 0.25 J missing at the end
    zeros = np.zeros_like(t)
    write_csv(folder / "monitors" / "thermal.csv",
              ["time", "particle_enthalpy", "gas_enthalpy", "heat_to_gas", "enthalpy_in", "enthalpy_out",
               "heat_from_walls", "heat_conducted_in", "mean_particle_temperature", "outlet_gas_temperature"],
              [t, particle_enthalpy, gas_enthalpy, given, enthalpy_in, enthalpy_out, walls, zeros, temperature,
               T_GAS_IN + 0.9 * (temperature - T_GAS_IN)])
    manifest = RunManifest.model_validate({
        "schema": 1, "case": "patil", "run_id": "M75_U1.20", "tier": "validation",
        "comparable_with_experiment": True, "conditions": {"bed_mass": 0.075, "U_bg": 1.2},
        "np": 2, "solver": "cfdDemRhoFoam", "end_time": 8.0, "averaging": PROTOCOL,
        "monitors": [{"name": "meanTemperature", "type": "particleScalarMean", "file": "monitors/meanTemperature.csv",
                      "interval": 0.05, "quantity": "particle_temperature", "field": "temperature"}],
    })
    write_run_manifest(folder, manifest)
    return folder


def quantity(results: dict[str, Any], name: str) -> dict[str, Any]:
    return next(q for q in results["quantities"] if q["name"] == name)


def test_prediction_statistics_of_a_thermal_run(tmp_path: Path) -> None:
    results = run_results(patil_validation_run(tmp_path), data_root=tmp_path / "empty")
    band = quantity(results, "mean_particle_temperature_batch_means")
    assert band["t"] == pytest.approx(0.375 + 0.8 * np.arange(10))  # the mean time of each batch's samples
    t = np.arange(0.0, 8.0 - 1e-9, 0.05)
    true_means = [bed_temperature(t[b * 16:(b + 1) * 16]).mean() for b in range(10)]
    assert band["mean"] == pytest.approx(true_means, abs=0.02)
    assert band["unit"] == "K" and len(set(band["ci95"])) == 1
    # the band is of the 0.01 K sample noise averaged over 16 samples: about 0.0025 K wide
    assert 0.001 < band["ci95"][0] < 0.02
    assert "experiment" not in band and "experiment" not in quantity(results, "mean_particle_temperature")
    outlet = quantity(results, "outlet_gas_temperature")
    assert outlet["unit"] == "K" and outlet["mean"][0] == pytest.approx(T_GAS_IN + 63.0, abs=0.05)
    assert quantity(results, "outlet_gas_temperature_batch_means")["ci95"][0] > 0.0
    balance = results["energy_balance"]
    given = balance["heat_given_by_particles"]
    assert given == pytest.approx(0.0758 * 840.0 * 70.0 * (1 - np.exp(-8.0 / TAU)), rel=1e-3)
    assert balance["heat_through_walls"] == pytest.approx(0.02 * given, rel=1e-9)
    assert balance["coupling_residual"] == pytest.approx(0.0, abs=1e-6)  # the CSV keeps 12 digits
    assert balance["residual"] == pytest.approx(0.25, abs=1e-6)
    assert balance["gas_residual"] == pytest.approx(0.25, abs=1e-6)
    assert balance["residual_relative"] == pytest.approx(0.25 / given)


@pytest.mark.parametrize("unit, offset", [("C", -273.15), ("K", 0.0), ("degC", -273.15)])
def test_a_user_data_file_brings_the_comparison_in_kelvin(tmp_path: Path, unit: str, offset: float) -> None:
    """Measured 1 K below the simulation at four times, in the file's own unit: the
    comparison says RMS 1 K and bias +1 K whatever the unit; points 2 K apart from the
    band are outside it."""
    run = patil_validation_run(tmp_path)
    data = tmp_path / "data"
    times = np.array([1.0, 3.0, 5.0, 7.0])
    no_data = run_results(run, data_root=data)
    assert "experiment" not in quantity(no_data, "mean_particle_temperature_batch_means")
    band = quantity(no_data, "mean_particle_temperature_batch_means")
    simulated = np.interp(times, band["t"], band["mean"])
    write_csv(data / "patil" / "M75_U1.20_temperature.csv", ["t_s", f"temperature_{unit}"],
              [times, simulated - 1.0 + offset])
    results = run_results(run, data_root=data)
    exp = quantity(results, "mean_particle_temperature_batch_means")["experiment"]
    assert exp["unit"] == "K" and exp["unit_in_file"] == unit
    assert exp["value"] == pytest.approx(simulated - 1.0)
    assert exp["rms_difference"] == pytest.approx(1.0, abs=1e-6)
    assert exp["mean_bias"] == pytest.approx(1.0, abs=1e-6)
    assert exp["fraction_inside_ci"] == 0.0
    raw = quantity(results, "mean_particle_temperature")["experiment"]
    assert raw["rms_difference"] == pytest.approx(1.0, abs=0.05)


def test_a_temperature_file_without_its_unit_is_refused_by_name(tmp_path: Path) -> None:
    run = patil_validation_run(tmp_path)
    data = tmp_path / "data"
    write_csv(data / "patil" / "M75_U1.20_temperature.csv", ["t_s", "temperature"],
              [np.array([1.0]), np.array([350.0])])
    with pytest.raises(ValueError, match=r"M75_U1.20_temperature.csv.*temperature_K.*temperature_C|unit"):
        run_results(run, data_root=data)
