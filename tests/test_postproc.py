"""postproc end to end on synthetic run folders written to the contracts/RUN_FOLDER.md contract."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from postproc.campaign_results import campaign_results
from postproc.run_results import run_results
from postproc.agreement import AGREEMENT_METRICS, agreement_metrics, data_dir, find_experiment, read_experiment_csv

REPO = Path(__file__).resolve().parents[1]
MULLER_WIDTH, MULLER_DX = 0.044, 0.001375  # 32 cells of 1.375 mm (report chapter 3)


def write_csv(path: Path, header: list[str], rows: np.ndarray) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    lines = [",".join(header)] + [",".join("nan" if math.isnan(v) else f"{v:.9g}" for v in row) for row in rows]
    path.write_text("\n".join(lines) + "\n")


def write_run(root: Path, manifest: dict) -> Path:
    run_dir = root / manifest["case"] / manifest["run_id"]
    run_dir.mkdir(parents=True, exist_ok=True)
    (run_dir / "run.json").write_text(json.dumps(manifest, indent=1))
    return run_dir


def muller_run(root: Path, u_in: float, rng: np.random.Generator) -> Path:
    """A Muller-like run: 16 void fraction boxes at y = 16.5 mm and 16 velocity boxes at 15.125 mm."""
    n_box = 16
    edges = np.linspace(0.0, MULLER_WIDTH, n_box + 1)
    centres = 0.5 * (edges[1:] + edges[:-1])
    boxes_eps = [[[edges[k], 0.0154, 0.0], [edges[k + 1], 0.0176, 0.01]] for k in range(n_box)]
    boxes_vel = [[[edges[k], 0.01375, 0.0], [edges[k + 1], 0.0165, 0.01]] for k in range(n_box)]
    manifest = {
        "schema": 1, "case": "muller", "run_id": f"U{u_in:g}", "tier": "smoke",
        "spec_file": "cases/muller/spec.yaml", "spec_hash": "sha256:abc", "conditions": {"U_in": u_in},
        "np": 1, "solver": "cfdDemFoam", "end_time": 2.2,
        "averaging": {"discard": 0.2, "batch_length": 0.2, "n_batches": 10},
        "monitors": [
            {"name": "voidfraction_y16.5", "type": "gasVolumeFraction", "file": "monitors/voidfraction_y16.5.csv",
             "interval": 0.01, "quantity": "void_fraction", "elevation": 0.0165, "boxes": boxes_eps,
             "x_centres": centres.tolist()},
            {"name": "velocity_y15.125", "type": "particleVelocity", "file": "monitors/velocity_y15.125.csv",
             "interval": 0.01, "quantity": "particle_velocity", "elevation": 0.015125, "boxes": boxes_vel},
        ],
        "particle_types": [{"type": 1, "diameter": 0.0012, "density": 1000.0, "count": 9144}],
    }
    run_dir = write_run(root, manifest)
    t = np.round(np.arange(0.0, 2.2 + 1e-9, 0.01), 10)
    profile = 0.45 + 0.1 * np.sin(np.pi * centres / MULLER_WIDTH)
    eps = profile + 0.02 * rng.standard_normal((t.size, n_box))
    write_csv(run_dir / "monitors/voidfraction_y16.5.csv", ["time"] + [f"eps_{k}" for k in range(n_box)],
              np.column_stack([t, eps]))
    counts = rng.integers(0, 6, (t.size, n_box)).astype(float)
    uy = -0.1 + 0.05 * rng.standard_normal((t.size, n_box))
    uy[counts == 0] = 0.0  # a solver that writes 0 for an empty box must not bias the mean
    cols, header = [t], ["time"]
    for k in range(n_box):
        cols += [counts[:, k], np.zeros(t.size), uy[:, k], np.zeros(t.size)]
        header += [f"n_{k}", f"ux_{k}", f"uy_{k}", f"uz_{k}"]
    write_csv(run_dir / "monitors/velocity_y15.125.csv", header, np.column_stack(cols))
    (run_dir / "timing.json").write_text(json.dumps({"wall_time_s": 12.5, "dem_s": 8.0}))
    return run_dir


def goldschmidt_run(root: Path, x1: float, seed: int, rng: np.random.Generator) -> Path:
    counts = {1: 2940, 2: 2000} if x1 == 0.25 else {1: 8810, 2: 670}
    manifest = {
        "schema": 1, "case": "goldschmidt", "run_id": f"X1_{x1:g}_seed{seed}", "tier": "smoke",
        "conditions": {"X_small": x1}, "seed": seed, "end_time": 6.0,
        "averaging": {"discard": 2.0, "batch_length": 1.0, "n_batches": 4},
        "monitors": [{"name": "typeHeights", "type": "particleTypeHeight", "file": "monitors/typeHeights.csv", "interval": 0.5}],
        "particle_types": [{"type": 1, "diameter": 0.0015, "density": 2525.0, "count": counts[1]},
                           {"type": 2, "diameter": 0.0025, "density": 2525.0, "count": counts[2]}],
    }
    run_dir = write_run(root, manifest)
    t = np.arange(0.0, 6.0 + 1e-9, 0.5)
    y_large = 0.075 - 0.01 * (1 - np.exp(-t)) + 0.001 * rng.standard_normal(t.size)
    y_small = 0.075 + 0.02 * (1 - np.exp(-t)) + 0.001 * rng.standard_normal(t.size)
    write_csv(run_dir / "monitors/typeHeights.csv", ["time", "n_1", "ymean_1", "n_2", "ymean_2"],
              np.column_stack([t, np.full(t.size, counts[1]), y_small, np.full(t.size, counts[2]), y_large]))
    return run_dir


def temperature_run(root: Path, case: str, run_id: str, time_origin: float | None) -> Path:
    monitor = {"name": "meanTemperature", "type": "particleScalarMean", "file": "monitors/meanTemperature.csv",
               "interval": 0.01, "field": "temperature"}
    if time_origin is not None:
        monitor["time_origin"] = time_origin
    manifest = {"schema": 1, "case": case, "run_id": run_id, "tier": "smoke", "conditions": {}, "end_time": 5.0,
                "monitors": [monitor], "particle_types": [{"type": 1, "diameter": 0.001, "density": 2500.0, "count": 100}]}
    run_dir = write_run(root, manifest)
    t = np.round(np.arange(0.0, 5.0 + 1e-9, 0.01), 10)
    temp = 293.15 + 70.0 * np.exp(-t / 2.0)
    n = np.full(t.size, 100.0)
    n[3] = 0.0
    write_csv(run_dir / "monitors/meanTemperature.csv", ["time", "n", "mean_temperature"], np.column_stack([t, n, temp]))
    return run_dir


@pytest.fixture
def campaign(tmp_path: Path) -> Path:
    rng = np.random.default_rng(5)
    root = tmp_path / "smoke"
    muller_run(root, 0.6, rng)
    muller_run(root, 0.9, rng)
    for x1 in (0.25, 0.75):
        for seed in (1, 2, 3):
            goldschmidt_run(root, x1, seed, rng)
    temperature_run(root, "patil", "M75_U1.20", None)
    temperature_run(root, "li_janssen", "Y0.2", 4.0)
    (root / "campaign.json").write_text(json.dumps({"tier": "smoke", "runs": [
        {"case": "patil", "run_id": "M75_U1.20", "state": "finished", "wall_time_s": 33.0}]}))
    return root


def quantity(result: dict, name: str) -> dict:
    return next(q for q in result["quantities"] if q["name"] == name)


def test_muller_data_files_are_found_in_a_fetched_data_directory(fixture_data_dir: Path) -> None:
    """The lookup by case, condition and elevation on the files `harness data fetch`
    writes (from the fixture upstream: the real names and columns, made-up values)."""
    from fixtures.upstream_data import muller_files

    rows = {f.file: len(f.csv_text.splitlines()) - 1 for f in muller_files()}
    vf = find_experiment("muller", "void_fraction", "U0.6", {"U_in": 0.6}, elevation=0.0165, root=fixture_data_dir)
    assert vf is not None and vf.file == "muller/U0.6_voidfraction_y16.4mm.csv"
    assert vf.x_column == "x_m" and vf.value_column == "void_fraction"
    assert len(vf.x) == rows["U0.6_voidfraction_y16.4mm.csv"] and 0.0 < vf.x.min() < vf.x.max() < MULLER_WIDTH
    upper = find_experiment("muller", "void_fraction", "U0.6", {"U_in": 0.6}, elevation=0.031625, root=fixture_data_dir)
    assert upper is not None and upper.file == "muller/U0.6_voidfraction_y31.2mm.csv"
    for elevation, name in ((0.015125, "y15mm"), (0.02475, "y25mm"), (0.034375, "y35mm")):
        v = find_experiment("muller", "particle_vertical_velocity", "U0.9", {"U_in": 0.9}, elevation=elevation,
                            root=fixture_data_dir)
        assert v is not None and v.file == f"muller/U0.9_velocity_{name}.csv"
        assert v.value_column == "v_p_mean_m_per_s" and len(v.x) == rows[f"U0.9_velocity_{name}.csv"]
    assert find_experiment("muller", "particle_vertical_velocity", "U0.6", {"U_in": 0.6}, elevation=0.015125,
                           root=fixture_data_dir) is None
    assert find_experiment("muller", "void_fraction", "U0.6", {"U_in": 0.6}, elevation=0.045, root=fixture_data_dir) is None


@pytest.mark.skipif(data_dir() is None, reason="the real experimental data directory is not present ($HARNESS_DATA_DIR "
                    "or ../shared/validation-data): the real files' values are not checked; the lookup is, on the "
                    "fixture (test_muller_data_files_are_found_in_a_fetched_data_directory)")
def test_muller_data_files_are_found_and_parsed() -> None:
    vf = find_experiment("muller", "void_fraction", "U0.6", {"U_in": 0.6}, elevation=0.0165)
    assert vf is not None and vf.file == "muller/U0.6_voidfraction_y16.4mm.csv"
    assert vf.x_column == "x_m" and vf.value_column == "void_fraction"
    assert len(vf.x) == 22 and 0.0 < vf.x.min() < vf.x.max() < MULLER_WIDTH
    assert np.all((0.3 < vf.value) & (vf.value < 1.0))
    upper = find_experiment("muller", "void_fraction", "U0.6", {"U_in": 0.6}, elevation=0.031625)
    assert upper is not None and upper.file == "muller/U0.6_voidfraction_y31.2mm.csv"
    for elevation, name in ((0.015125, "y15mm"), (0.02475, "y25mm"), (0.034375, "y35mm")):
        v = find_experiment("muller", "particle_vertical_velocity", "U0.9", {"U_in": 0.9}, elevation=elevation)
        assert v is not None and v.file == f"muller/U0.9_velocity_{name}.csv"
        assert v.value_column == "v_p_mean_m_per_s" and v.value[0] < 0.0 < v.value.max()  # down at the wall, up in the core
    # no velocity data at U = 0.6, and no file within 3 mm of 45 mm
    assert find_experiment("muller", "particle_vertical_velocity", "U0.6", {"U_in": 0.6}, elevation=0.015125) is None
    assert find_experiment("muller", "void_fraction", "U0.6", {"U_in": 0.6}, elevation=0.045) is None
    assert find_experiment("link", "particle_vertical_velocity", "B1", {}, elevation=0.015) is None


def test_agreement_metrics_hand_example() -> None:
    m = agreement_metrics([0.0, 1.0, 2.0], [0.0, 1.0, 2.0], [0.1, 0.1, 0.5], [0.5, 1.5, 3.0], [0.5, 2.0, 1.0])
    # at 0.5: sim 0.5, diff 0, ci 0.1 -> inside; at 1.5: sim 1.5, diff -0.5, ci 0.3 -> outside; 3.0 out of range
    assert m["n_points"] == 2 and m["n_outside_range"] == 1
    assert m["rms_difference"] == pytest.approx(math.sqrt(0.125))
    assert m["mean_bias"] == pytest.approx(-0.25)
    assert m["fraction_inside_ci"] == pytest.approx(0.5)
    assert m["simulated_at_x"] == pytest.approx([0.5, 1.5, None])
    no_ci = agreement_metrics([0.0, 1.0], [1.0, 1.0], None, [0.5], [2.0])
    assert no_ci["fraction_inside_ci"] is None and no_ci["mean_bias"] == pytest.approx(-1.0)


def test_experiment_csv_units_from_header(tmp_path: Path) -> None:
    f = tmp_path / "p.csv"
    f.write_text("x_mm,v_p_std_m_per_s\n20,0.3\n10,0.2\n")
    exp = read_experiment_csv(f)
    assert exp.x.tolist() == pytest.approx([0.01, 0.02]) and exp.value.tolist() == [0.2, 0.3]


def test_run_results_structure_and_values(campaign: Path, fixture_data_dir: Path,
                                         monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("HARNESS_DATA_DIR", str(fixture_data_dir))
    run_dir = campaign / "muller" / "U0.9"
    result = run_results(run_dir)
    on_disk = json.loads((run_dir / "results.json").read_text())
    assert on_disk == result
    assert (result["schema"], result["case"], result["run_id"], result["tier"]) == (1, "muller", "U0.9", "smoke")
    assert result["spec_hash"] == "sha256:abc" and result["wall_time_s"] == 12.5 and result["problems"] == []
    names = {q["name"] for q in result["quantities"]}
    assert names == {"void_fraction_y16.5", "particle_vertical_velocity_y15.125", "particle_vertical_velocity_std_y15.125",
                     "particle_vertical_velocity_visit_weighted_y15.125"}

    vf = quantity(result, "void_fraction_y16.5")
    assert vf["kind"] == "profile" and vf["unit"] == "-" and len(vf["x"]) == len(vf["mean"]) == len(vf["ci95"]) == 16
    centres = np.linspace(0, MULLER_WIDTH, 17)[:-1] + MULLER_WIDTH / 32
    truth = 0.45 + 0.1 * np.sin(np.pi * centres / MULLER_WIDTH)
    assert np.all(np.abs(np.array(vf["mean"]) - truth) < 4 * np.array(vf["ci95"]))
    d = vf["diagnostics"][0]
    assert d["n_batches"] == 10 and d["batch_length"] == 0.2 and d["samples_per_batch"] == [20] * 10
    assert d["n_samples"] == 200 and d["n_excluded_empty"] == 0
    # white-noise input: the 5 % independence test fires for about 1 box in 20, never the batch-count warning
    assert sum(bool(p["warnings"]) for p in vf["diagnostics"]) <= 4
    assert not any("< 10" in w for p in vf["diagnostics"] for w in p["warnings"])
    for key in ("lag1_autocorrelation", "von_neumann_ratio", "batch_means", "correlation_criterion"):
        assert key in d
    assert vf["inputs"] == {"monitor": "monitors/voidfraction_y16.5.csv", "columns": [f"eps_{k}" for k in range(16)],
                            "interval": 0.01, "discard": 0.2, "batch_length": 0.2, "n_batches": 10,
                            "monitor_quantity": "void_fraction"}
    assert result["comparable_with_experiment"] is False
    assert result["agreement"] == "pipeline check: not comparable with the experiment"
    # a smoke run names the data but carries no agreement metric
    exp = vf["experiment"]
    assert exp["file"] == "muller/U0.9_voidfraction_y16.4mm.csv" and exp["comparable_with_experiment"] is False
    rows = (fixture_data_dir / exp["file"]).read_text().splitlines()[1:]
    assert len(exp["x"]) == len(exp["value"]) == len(rows)
    assert exp["value"] == pytest.approx([float(r.split(",")[1]) for r in rows])
    assert not set(exp) & set(AGREEMENT_METRICS)
    # the same run as a comparable tier's: metrics against the data
    manifest = json.loads((run_dir / "run.json").read_text())
    (run_dir / "run.json").write_text(json.dumps({**manifest, "tier": "validation", "comparable_with_experiment": True}))
    exp = quantity(run_results(run_dir), "void_fraction_y16.5")["experiment"]
    assert exp["n_points"] + exp["n_outside_range"] == len(rows) and exp["n_outside_range"] == 2  # 1 and 43 mm
    for key in ("rms_difference", "mean_bias", "fraction_inside_ci"):
        assert isinstance(exp[key], float)
    assert 0.0 <= exp["fraction_inside_ci"] <= 1.0

    vel = quantity(result, "particle_vertical_velocity_y15.125")
    # empty boxes (n_k = 0, written as uy = 0) are excluded: the mean stays at -0.1, not pulled towards 0
    assert np.all(np.abs(np.array(vel["mean"]) + 0.1) < 0.02)
    velocity_csv = np.genfromtxt(run_dir / "monitors/velocity_y15.125.csv", delimiter=",", names=True)
    in_window = (velocity_csv["time"] >= 0.2 - 1e-9) & (velocity_csv["time"] < 2.2 - 1e-9)
    assert vel["diagnostics"][0]["n_excluded_empty"] == int(np.sum(velocity_csv["n_0"][in_window] == 0)) > 0
    visits = quantity(result, "particle_vertical_velocity_visit_weighted_y15.125")
    assert visits["statistic"] == "visit_weighted_mean" and np.all(np.abs(np.array(visits["mean"]) + 0.1) < 0.02)
    std = quantity(result, "particle_vertical_velocity_std_y15.125")
    assert std["statistic"] == "std" and np.all(np.abs(np.array(std["mean"]) - 0.05) < 0.01)
    assert all(c > 0 for c in std["ci95"])


def test_curves_temperature_and_segregation(campaign: Path) -> None:
    patil = run_results(campaign / "patil" / "M75_U1.20")
    temp = quantity(patil, "mean_particle_temperature")
    assert temp["kind"] == "curve" and temp["unit"] == "K" and temp["ci95"] is None
    assert temp["t"][0] == 0.0 and temp["mean"][0] == pytest.approx(363.15)
    assert temp["mean"][3] is None  # no particle counted in that sample: missing, not 0 K
    assert "experiment" not in temp
    lj = run_results(campaign / "li_janssen" / "Y0.2")
    temp = quantity(lj, "mean_particle_temperature")
    assert temp["time_origin"] == 4.0 and temp["t"][0] == pytest.approx(0.0) and temp["t"][-1] == pytest.approx(1.0)
    assert temp["mean"][0] == pytest.approx(293.15 + 70.0 * math.exp(-2.0))

    gs = run_results(campaign / "goldschmidt" / "X1_0.25_seed1")
    s = quantity(gs, "segregation_index")
    assert s["kind"] == "curve" and s["small_type"] == 1 and s["large_type"] == 2
    assert s["small_mass_fraction"] == pytest.approx(2940 * 1.5**3 / (2940 * 1.5**3 + 2000 * 2.5**3))
    assert abs(s["mean"][0]) < 0.05 and s["mean"][-1] > 0.2
    scalar = quantity(gs, "segregation_index_time_mean")
    assert scalar["kind"] == "scalar" and scalar["diagnostics"][0]["n_batches"] == 4
    assert any("< 10" in w for w in scalar["diagnostics"][0]["warnings"])


def settling_goldschmidt_run(root: Path, seed: int, time_origin: float | None = 2.0) -> Path:
    """A Goldschmidt run as harness generate writes it (time_origin 2 s) whose raw times start
    at 0: falling particles until 2 s (large ones first, so s is far below 0), then
    s(t) = 0.4 (1 - exp(-(t - 2))) exactly, with ybar_large fixed at 0.06 m."""
    x1 = 0.25
    counts = {1: 2940, 2: 2000}
    manifest = {
        "schema": 1, "case": "goldschmidt", "run_id": f"X1_0.25_seed{seed}", "tier": "release",
        "conditions": {"X_small": x1}, "seed": seed, "end_time": 6.0,
        "averaging": {"method": "replicates", "discard": 2.0, "batch_length": 1.0, "n_batches": 4},
        "monitors": [{"name": "typeHeights", "type": "particleTypeHeight", "file": "monitors/typeHeights.csv",
                      "interval": 0.25}],
        "particle_types": [{"type": 1, "diameter": 0.0015, "density": 2525.0, "count": counts[1], "role": "small"},
                           {"type": 2, "diameter": 0.0025, "density": 2525.0, "count": counts[2], "role": "large"}],
    }
    if time_origin is not None:
        manifest["time_origin"] = time_origin
    run_dir = write_run(root, manifest)
    t = np.arange(0.0, 6.0 + 1e-9, 0.25)
    x1_mass = counts[1] * 1.5**3 / (counts[1] * 1.5**3 + counts[2] * 2.5**3)
    s_max = (2 - x1_mass) / (1 - x1_mass)
    s = np.where(t < 2.0 - 1e-9, -5.0, 0.4 * (1 - np.exp(-(t - 2.0))))
    y_large = np.where(t < 2.0 - 1e-9, 0.3 - 0.1 * t, 0.06)
    y_small = y_large * (1 + s * (s_max - 1))  # report eqs. 3-4 solved for ybar_small
    write_csv(run_dir / "monitors/typeHeights.csv", ["time", "n_1", "ymean_1", "n_2", "ymean_2"],
              np.column_stack([t, np.full(t.size, counts[1]), y_small, np.full(t.size, counts[2]), y_large]))
    return run_dir


def test_goldschmidt_segregation_on_the_reports_time_axis(tmp_path: Path) -> None:
    """Report ch. 5: the first 2 s are disregarded; s(t) starts at t = 0 s = 2 s simulated."""
    root = tmp_path / "release"
    for seed in (1, 2):
        settling_goldschmidt_run(root, seed)
    result = run_results(root / "goldschmidt" / "X1_0.25_seed1")
    s = quantity(result, "segregation_index")
    t = np.arange(0.0, 4.0 + 1e-9, 0.25)
    assert s["time_origin"] == 2.0 and s["t"] == pytest.approx(t.tolist(), abs=1e-12)
    assert s["mean"] == pytest.approx((0.4 * (1 - np.exp(-t))).tolist(), abs=1e-9)  # no settling sample
    for ty in (1, 2):
        h = quantity(result, f"mean_height_type{ty}")
        assert h["time_origin"] == 2.0 and h["t"] == s["t"]
    assert quantity(result, "mean_height_type2")["mean"] == pytest.approx([0.06] * len(t))
    # the time mean uses run.json's averaging window (simulated time, 2-6 s): settling excluded too
    scalar = quantity(result, "segregation_index_time_mean")
    window = np.arange(2.0, 6.0 - 1e-9, 0.25)
    assert scalar["mean"] == pytest.approx(np.mean(0.4 * (1 - np.exp(-(window - 2.0)))), rel=1e-9)
    campaign = campaign_results(root, progress=False)
    (group,) = campaign["replicate_groups"]
    seg = next(q for q in group["quantities"] if q["name"] == "segregation_index")
    assert seg["n_replicates"] == 2 and seg["t"][0] == 0.0 and seg["t"][-1] == pytest.approx(4.0)
    # without a time origin (older run folders) the raw axis and the settling stay
    raw = run_results(settling_goldschmidt_run(tmp_path / "old", 1, time_origin=None))
    s_raw = quantity(raw, "segregation_index")
    assert "time_origin" not in s_raw and s_raw["t"][-1] == 6.0 and s_raw["mean"][0] == pytest.approx(-5.0)


def make_comparable(run_dir: Path) -> None:
    manifest = json.loads((run_dir / "run.json").read_text())
    (run_dir / "run.json").write_text(json.dumps({**manifest, "tier": "validation", "comparable_with_experiment": True}))


def test_user_added_data_file_appears_without_code_change(campaign: Path, tmp_path: Path) -> None:
    data = tmp_path / "data"
    (data / "patil").mkdir(parents=True)
    (data / "patil" / "M75_U1.20_temperature.csv").write_text("t_s,temperature_K\n0.5,340\n1.0,330\n")
    smoke = run_results(campaign / "patil" / "M75_U1.20", data_root=data)
    exp = quantity(smoke, "mean_particle_temperature")["experiment"]
    assert exp["file"] == "patil/M75_U1.20_temperature.csv" and not set(exp) & set(AGREEMENT_METRICS)
    make_comparable(campaign / "patil" / "M75_U1.20")
    result = run_results(campaign / "patil" / "M75_U1.20", data_root=data)
    exp = quantity(result, "mean_particle_temperature")["experiment"]
    assert exp["file"] == "patil/M75_U1.20_temperature.csv" and exp["n_points"] == 2
    sim = [293.15 + 70.0 * math.exp(-0.25), 293.15 + 70.0 * math.exp(-0.5)]
    assert exp["mean_bias"] == pytest.approx(np.mean(np.array(sim) - [340, 330]), abs=1e-3)
    assert exp["fraction_inside_ci"] is None  # single run: no CI band on a curve


def test_campaign_results_with_replicate_groups(campaign: Path) -> None:
    result = campaign_results(campaign, progress=False)
    assert json.loads((campaign / "results.json").read_text()) == result
    assert result["schema"] == 1 and result["tier"] == "smoke" and result["campaign"] == "smoke"
    assert len(result["runs"]) == 10 and result["failures"] == []
    patil = next(r for r in result["runs"] if r["case"] == "patil")
    assert patil["wall_time_s"] == 33.0 and patil["state"] == "finished"
    groups = {g["group"]: g for g in result["replicate_groups"]}
    assert set(groups) == {"X1_0.25", "X1_0.75"}
    g = groups["X1_0.25"]
    assert g["case"] == "goldschmidt" and sorted(g["runs"]) == [f"X1_0.25_seed{i}" for i in (1, 2, 3)]
    seg = next(q for q in g["quantities"] if q["name"] == "segregation_index")
    assert seg["n_replicates"] == 3 and len(seg["t"]) == len(seg["mean"]) == len(seg["ci95"]) == 13
    runs = [r for r in result["runs"] if r["run_id"] in g["runs"]]
    per_run = np.array([next(q["mean"] for q in r["quantities"] if q["name"] == "segregation_index") for r in runs])
    assert seg["mean"] == pytest.approx(per_run.mean(axis=0).tolist())
    assert all(c > 0 for c in seg["ci95"])


def test_python_m_postproc(campaign: Path) -> None:
    proc = subprocess.run([sys.executable, "-m", "postproc", str(campaign)], cwd=REPO, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "10 runs, 2 replicate groups, 0 failures" in proc.stdout
    assert json.loads((campaign / "results.json").read_text())["runs"]


def test_replicate_key_from_seed_anywhere() -> None:
    from postproc.campaign_results import replicate_key

    base = {"case": "goldschmidt", "run_id": "X1_0.25_s2", "conditions": {"X_small": 0.25}}
    assert replicate_key(base) is None
    top = replicate_key({**base, "seed": 2})
    inside = replicate_key({**base, "conditions": {"X_small": 0.25, "seed": 2}})
    assert top == inside and top[1].startswith("X1_0.25|")
    other = replicate_key({**base, "run_id": "X1_0.75_s2", "conditions": {"X_small": 0.75}, "seed": 2})
    assert other != top
    assert replicate_key({**base, "replicate_group": "mix"}) == ("goldschmidt", "mix")
    by_id = replicate_key({**base, "run_id": "X1_0.25_seed4"})
    assert by_id == top


def test_missing_or_broken_monitor_is_a_problem_not_a_crash(campaign: Path) -> None:
    run_dir = campaign / "muller" / "U0.6"
    (run_dir / "monitors/velocity_y15.125.csv").unlink()
    (run_dir / "monitors/voidfraction_y16.5.csv").write_text("t,eps_0\n0,0.5\n")
    result = run_results(run_dir)
    assert result["quantities"] == []
    assert len(result["problems"]) == 2
    assert any("missing" in p for p in result["problems"]) and any("'time'" in p for p in result["problems"])
