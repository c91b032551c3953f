"""Issue 6: cfdDemRhoFoam thermal and reacting checks (harness/verification/thermal.py)
and the Patil / Li-Janssen smoke runs through the generated run folders."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from fixtures.built import needs_built

from harness.toolchain_env import foam_environment
from harness.verification import thermal

REPO = Path(__file__).resolve().parents[1]


# The unit tests here run without the toolchain; a solver test fails, naming the binary and
# `make setup`, when cfdDemRhoFoam is not built (fixtures/built.py).
needs_solver = needs_built(thermal.SOLVER)


def test_gunn_nusselt_limits() -> None:
    # eps = 1, Re = 0: 7 - 10 + 5 = 2 (the lone-sphere conduction limit)
    assert thermal.gunn_nusselt(1.0, 0.0, 0.7) == pytest.approx(2.0)
    # hand evaluation of eq. at eps 0.5, Re 100, Pr 0.7
    pr3 = 0.7 ** (1 / 3)
    expected = (7 - 5 + 1.25) * (1 + 0.7 * 100**0.2 * pr3) + (1.33 - 1.2 + 0.3) * 100**0.7 * pr3
    assert thermal.gunn_nusselt(0.5, 100.0, 0.7) == pytest.approx(expected, rel=1e-12)


def test_adsorption_law_has_no_desorption() -> None:
    law = thermal.AdsorptionLaw()
    assert law.qe(1.0) == pytest.approx(0.17)
    assert law.rate(0.2, 300.0, 0.2) == 0.0  # q above q_e: no desorption
    # E_a < 0: faster when colder
    assert law.rate(0.0, 290.0, 0.4) > law.rate(0.0, 310.0, 0.4) > 0


def _thermal_log(hp: list[float], hg: list[float]) -> pd.DataFrame:
    return pd.DataFrame({"time": np.arange(len(hp)) * 0.01, "particle_enthalpy": hp, "gas_enthalpy": hg,
                         "heat_to_gas": np.array(hp[0]) - np.array(hp)})


def test_energy_verdict_needs_heat_exchanged_as_well_as_no_drift() -> None:
    excess = 10.0  # J: m_p c_p (T_p - T_g)
    # Particles give 2 J (20 % of the excess) to the gas, H conserved: passes.
    good = thermal.energy_verdict(_thermal_log([30.0, 29.0, 28.0], [5.0, 6.0, 7.0]), excess)
    assert good.passed, good.detail
    assert good.value == pytest.approx(0.0, abs=1e-15)
    # No heat exchanged (h = 0): no drift either, and still a failure.
    none = thermal.energy_verdict(_thermal_log([30.0, 30.0, 30.0], [5.0, 5.0, 5.0]), excess)
    assert not none.passed and "no heat exchanged" in none.detail
    # 4 % of the excess: below the 5 % threshold.
    little = thermal.energy_verdict(_thermal_log([30.0, 29.8, 29.6], [5.0, 5.2, 5.4]), excess)
    assert not little.passed
    # Heat exchanged but energy created: the drift fails it.
    drift = thermal.energy_verdict(_thermal_log([30.0, 29.0, 28.0], [5.0, 6.0, 7.1]), excess)
    assert not drift.passed and drift.value == pytest.approx(0.1 / 30.0)


@pytest.mark.verification
@pytest.mark.timeout(600)
@needs_solver
def test_lumped_cooling(tmp_path: Path) -> None:
    [r] = thermal.check_lumped_cooling(tmp_path)
    assert r.passed, r.detail


@pytest.mark.verification
@pytest.mark.timeout(600)
@needs_solver
def test_energy_conservation(tmp_path: Path) -> None:
    [r] = thermal.check_energy_conservation(tmp_path)
    assert r.passed, r.detail
    assert "heat lost by the particles" in r.detail


@pytest.mark.verification
@pytest.mark.timeout(600)
@needs_solver
def test_adsorption_kinetics_and_mass(tmp_path: Path) -> None:
    results = thermal.check_adsorption(tmp_path)
    assert [r.name for r in results] == [thermal.KINETICS, thermal.MASS, thermal.MASS_BASIS,
                                         thermal.ADSORPTION_ENERGY]
    for r in results:
        assert r.passed, f"{r.name}: {r.detail}"


@pytest.mark.integration
@pytest.mark.timeout(900)
@needs_solver
@pytest.mark.parametrize("case,run_id", [("patil", "M75_U1.20"), ("li_janssen", "Y0.4")])
def test_smoke_run_writes_mean_temperature(tmp_path: Path, case: str, run_id: str) -> None:
    env = foam_environment()
    subprocess.run([str(REPO / ".venv/bin/python"), "-m", "harness", "generate", "--tier", "smoke",
                    "--case", case, "--out", str(tmp_path)], cwd=REPO, check=True, env=env)
    folder = tmp_path / case / run_id
    manifest = json.loads((folder / "run.json").read_text())
    for cmd in manifest["commands"]["prepare"] + manifest["commands"]["solve"]:
        with (folder / f"log.{cmd[0]}").open("w") as log:
            subprocess.run(cmd, cwd=folder, env=env, check=True, stdout=log, stderr=subprocess.STDOUT, timeout=170)
    mean_t = pd.read_csv(folder / "monitors" / "meanTemperature.csv")
    assert mean_t["time"].iloc[-1] == pytest.approx(manifest["end_time"], rel=1e-6)
    assert len(mean_t) >= 10
    t = mean_t["mean_temperature"].to_numpy()
    assert np.all(np.isfinite(t))
    log = pd.read_csv(folder / "monitors" / "thermal.csv")
    t_gas = log["mean_gas_temperature"].to_numpy()
    if case == "patil":
        # hot beads in cold nitrogen: they cool, the gas warms, all within 293..363 K
        assert t[-1] < t[0] - 0.1
        assert t_gas[-1] > t_gas[0]
        assert 293.0 < t.min() and t.max() <= 363.15 + 1e-6
    else:
        # the smoke tier's schedule (reduce.schedule_scale 0.01): the CO2 feed ramps in
        # over 37.5-42.5 ms. Before it the beads at 297 K cool in 289 K gas with no
        # loading; after it CO2 is adsorbed and its heat (-30 kJ/mol, eq. 9) warms them.
        feed_start = 3.75 * 0.01
        before = (mean_t["time"] < feed_start - 1e-9).to_numpy()
        assert before.sum() >= 5 and (~before).sum() >= 3
        assert t[before][-1] < t[0]
        loading = log["mean_loading"].to_numpy()
        log_before = (log["time"] < feed_start - 1e-9).to_numpy()
        assert np.allclose(loading[log_before], 0.0, atol=1e-12)
        assert loading[-1] > 1e-6
        assert t[-1] > t[before][-1]


def _adsorption_log(q: list[float], particle_mass: list[float], feed: list[float], hp: list[float],
                    hg: list[float]) -> pd.DataFrame:
    return pd.DataFrame({"time": np.arange(len(q)) * 0.01, "mean_loading": q, "particle_mass": particle_mass,
                         "gas_feed_mass": feed, "particle_enthalpy": hp, "gas_enthalpy": hg})


def test_adsorbed_mass_is_on_the_dry_basis() -> None:
    dry = 1e-3  # kg of adsorbent
    # q 0 -> 0.1: dry basis gains 1e-4 kg; a wet basis (m_p (1 + q) dq) gains more
    good = thermal.adsorbed_mass_verdict(_adsorption_log([0.0, 0.1], [dry, dry + 1e-4], [1, 1], [0, 0], [0, 0]), dry)
    assert good.passed and good.value == pytest.approx(0.0, abs=1e-12)
    wet = thermal.adsorbed_mass_verdict(_adsorption_log([0.0, 0.1], [dry, dry + 1.05e-4], [1, 1], [0, 0], [0, 0]), dry)
    assert not wet.passed and wet.value == pytest.approx(0.05)
    none = thermal.adsorbed_mass_verdict(_adsorption_log([0.0, 0.0], [dry, dry], [1, 1], [0, 0], [0, 0]), dry)
    assert not none.passed and "no loading" in none.detail


def test_adsorption_energy_balance_counts_the_heat_of_adsorption() -> None:
    dh = -6.82e5  # J/kg, exothermic
    adsorbed = np.array([0.0, 1e-6, 2e-6])
    feed = list(1e-3 - adsorbed)
    # the heat released, -dH M_ads, shared between beads and gas: conserved
    released = -dh * adsorbed
    ok = thermal.adsorption_energy_verdict(_adsorption_log([0, 0.1, 0.2], [0, 0, 0], feed, list(10 + 0.7 * released),
                                                           list(5 + 0.3 * released)), dh)
    assert ok.passed and ok.value == pytest.approx(0.0, abs=1e-12)
    # a solver that drops the heat of adsorption: H_p + H_g flat, off by all of it
    dropped = thermal.adsorption_energy_verdict(_adsorption_log([0, 0.1, 0.2], [0, 0, 0], feed, [10, 10, 10],
                                                                [5, 5, 5]), dh)
    assert not dropped.passed and dropped.value == pytest.approx(1.0)
