"""Synthetic campaigns for the report's and compare's tests (and for a quick demo).

Writes a campaign folder exactly as harness/RUN_FOLDER.md and the campaign manifest
describe (run.json, monitor CSVs, timing.json, campaign.json, a minimal spec YAML per
case), with monitor series drawn from AR(1) noise around smooth profiles, so the
statistics stage has something realistic to chew on. Not physics: test support only.

    python -m report.synthetic OUT_DIR    # write a synthetic smoke campaign
"""

from __future__ import annotations

import csv
import json
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np



@dataclass(frozen=True)
class SyntheticRun:
    case: str
    run_id: str
    conditions: dict[str, float]


MULLER_WIDTH = 0.044
GOLDSCHMIDT_COUNTS = {0.25: (29400, 20000), 0.75: (88200, 6700)}  # report eqs. 5-6, small then large
LINK_WIDTH = 0.154
SYNTHETIC_HOST = "synthetic-host"
AVERAGING = {"discard": 0.2, "batch_length": 0.2, "n_batches": 4}
END_TIME = AVERAGING["discard"] + AVERAGING["batch_length"] * AVERAGING["n_batches"]


def smoke_runs(seeds: int = 1) -> list[SyntheticRun]:
    runs = [
        SyntheticRun("muller", "U0.6", {"U_in": 0.6}),
        SyntheticRun("muller", "U0.9", {"U_in": 0.9}),
        SyntheticRun("link", "B1", {"U_in": 2.5, "U_jet": 55.0}),
        SyntheticRun("link", "B2", {"U_in": 2.5, "U_jet": 82.5}),
        SyntheticRun("link", "B3", {"U_in": 3.5, "U_jet": 59.58}),
    ]
    for x1 in (0.25, 0.75):
        for seed in range(1, seeds + 1):
            runs.append(SyntheticRun("goldschmidt", f"X1_{x1}_seed{seed}", {"X_1": x1, "seed": seed}))
    for mass, velocity in ((75, 1.343), (75, 1.724), (75, 1.914), (125, 1.343), (125, 1.724)):
        runs.append(SyntheticRun("patil", f"M{mass}_U{velocity}", {"bed_mass_g": mass, "U_in": velocity}))
    for y in (0.2, 0.4, 0.6):
        runs.append(SyntheticRun("li_janssen", f"Y{y}", {"Y_CO2": y}))
    return runs


def ar1(rng: np.random.Generator, n: int, phi: float, sigma: float, shape: tuple[int, ...] = ()) -> np.ndarray:
    """AR(1) noise with stationary standard deviation sigma, n samples along axis 0."""
    out = np.empty((n, *shape))
    out[0] = rng.normal(0.0, sigma, shape)
    innovation = sigma * math.sqrt(1.0 - phi**2)
    for i in range(1, n):
        out[i] = phi * out[i - 1] + rng.normal(0.0, innovation, shape)
    return out


def box_centres(width: float, n: int) -> list[float]:
    dx = width / n
    return [dx * (k + 0.5) for k in range(n)]


def _write_csv(path: Path, header: list[str], rows: np.ndarray) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(header)
        for row in rows:
            writer.writerow(["nan" if not np.isfinite(v) else f"{v:.6g}" for v in row])


def _monitors_for(run: SyntheticRun, rng: np.random.Generator, folder: Path) -> list[dict[str, Any]]:
    monitors: list[dict[str, Any]] = []
    if run.case in ("muller", "link"):
        width, n_boxes, interval = (MULLER_WIDTH, 16, 0.01) if run.case == "muller" else (LINK_WIDTH, 14, 0.005)
        xs = np.asarray(box_centres(width, n_boxes))
        t = np.arange(0.0, END_TIME + 1e-9, interval)
        u = run.conditions["U_in"]
        specs: list[tuple[str, str, float]] = []
        if run.case == "muller":
            specs += [("voidfraction_y16.5", "gasVolumeFraction", 0.0165), ("voidfraction_y31.625", "gasVolumeFraction", 0.031625)]
            specs += [(f"velocity_y{e * 1e3:g}", "particleVelocity", e) for e in (0.015125, 0.02475, 0.034375)]
        else:
            specs += [(f"velocity_y{e * 1e3:g}", "particleVelocity", e) for e in (0.015, 0.025)]
        for name, mtype, elevation in specs:
            shape_x = np.sin(np.pi * xs / width)
            if mtype == "gasVolumeFraction":
                mean = 0.45 + (0.15 + 0.1 * u) * shape_x * (1.0 - 8.0 * elevation)
                series = np.clip(mean + ar1(rng, len(t), 0.8, 0.03, (n_boxes,)), 0.36, 1.0)
                header = ["time"] + [f"eps_{k}" for k in range(n_boxes)]
                rows = np.column_stack([t, series])
            else:
                mean_uy = 0.3 * u * np.cos(2 * np.pi * xs / width) * (1.0 - 5.0 * elevation)
                uy = mean_uy + ar1(rng, len(t), 0.8, 0.1, (n_boxes,))
                counts = rng.poisson(6.0, (len(t), n_boxes)).astype(float)
                empty = counts == 0
                cols: list[np.ndarray] = [t]
                for k in range(n_boxes):
                    ux = rng.normal(0.0, 0.05, len(t))
                    uz = rng.normal(0.0, 0.01, len(t))
                    uyk = uy[:, k].copy()
                    for arr in (ux, uyk, uz):
                        arr[empty[:, k]] = np.nan
                    cols += [counts[:, k], ux, uyk, uz]
                header = ["time"] + [f"{c}_{k}" for k in range(n_boxes) for c in ("n", "ux", "uy", "uz")]
                rows = np.column_stack(cols)
            _write_csv(folder / "monitors" / f"{name}.csv", header, rows)
            half = width / n_boxes / 2
            monitors.append(
                {
                    "name": name,
                    "type": mtype,
                    "file": f"monitors/{name}.csv",
                    "interval": interval,
                    "quantity": "void_fraction" if mtype == "gasVolumeFraction" else "particle_velocity",
                    "elevation": elevation,
                    "boxes": [[[x - half, elevation - half, 0.0], [x + half, elevation + half, 0.01]] for x in xs],
                    "x_centres": [float(x) for x in xs],
                }
            )
    elif run.case == "goldschmidt":
        t = np.arange(0.0, END_TIME + 1e-9, 0.05)
        x1 = run.conditions["X_1"]
        separation = 0.5 if x1 < 0.5 else 0.05  # the X_1 = 0.25 mixture segregates
        y_large = 0.08 - 0.01 * separation * (1 - np.exp(-t)) + ar1(rng, len(t), 0.5, 0.001)
        y_small = 0.08 + 0.04 * separation * (1 - np.exp(-t)) + ar1(rng, len(t), 0.5, 0.001)
        n_small, n_large = GOLDSCHMIDT_COUNTS[x1]
        rows = np.column_stack([t, np.full_like(t, n_small), y_small, np.full_like(t, n_large), y_large])
        _write_csv(folder / "monitors" / "typeHeights.csv", ["time", "n_1", "ymean_1", "n_2", "ymean_2"], rows)
        monitors.append({"name": "typeHeights", "type": "particleTypeHeight", "file": "monitors/typeHeights.csv",
                         "interval": 0.05, "quantity": "mean_height"})
    else:
        t = np.arange(0.0, END_TIME + 1e-9, 0.01)
        if run.case == "patil":
            rate = 1.2 * run.conditions["U_in"] * 75.0 / run.conditions["bed_mass_g"]
            temp = 293.15 + 70.0 * np.exp(-rate * t)
        else:
            temp = 295.5 + 12.0 * run.conditions["Y_CO2"] * t * np.exp(-t)
        temp = temp + ar1(rng, len(t), 0.5, 0.02)
        rows = np.column_stack([t, np.full_like(t, 10508.0), temp])
        _write_csv(folder / "monitors" / "meanTemperature.csv", ["time", "n", "mean_temperature"], rows)
        monitors.append({"name": "meanTemperature", "type": "particleScalarMean", "file": "monitors/meanTemperature.csv",
                         "interval": 0.01, "quantity": "particle_temperature", "field": "temperature"})
    return monitors


def _particle_types(run: SyntheticRun) -> list[dict[str, Any]]:
    if run.case == "goldschmidt":
        n_small, n_large = GOLDSCHMIDT_COUNTS[run.conditions["X_1"]]
        return [{"type": 1, "diameter": 0.00151, "density": 2525.0, "count": n_small},
                {"type": 2, "diameter": 0.00249, "density": 2525.0, "count": n_large}]
    return [{"type": 1, "diameter": 0.0012, "density": 1000.0, "count": 9144}]


SPEC_TEMPLATE: dict[str, dict[str, Any]] = {
    "muller": {"title": "Müller cold-flow fluidized bed (synthetic)",
               "geometry": {"Lx": "44 mm", "Ly": "176 mm", "Lz": "10 mm"},
               "particles": {"diameter": "1.2 mm", "density": "1000 kg/m3", "count": 9144},
               "contact": {"restitution_pp": 0.95, "friction_pp": 0.1, "tau_coll": "1e-4 s"},
               "gas": {"density": "1.2 kg/m3", "viscosity": "1.8e-5 Pa s"}},
    "link": {"title": "Link spout-fluidized bed (synthetic)",
             "geometry": {"Lx": "154 mm", "Ly": "1000 mm", "Lz": "84 mm"},
             "particles": {"diameter": "4.04 mm", "density": "2526 kg/m3"}},
    "goldschmidt": {"title": "Goldschmidt bi-disperse bed (synthetic)",
                    "particles": [{"diameter": "1.51 mm"}, {"diameter": "2.49 mm"}]},
    "patil": {"title": "Patil thermal fluidized bed (synthetic)", "gas": {"inlet_temperature": "293.15 K"}},
    "li_janssen": {"title": "Li-Janssen adsorbing bed (synthetic)", "gas": {"inlet_temperature": "289.15 K"}},
}


def write_campaign(root: Path, seeds: int = 1, with_specs: bool = True, tier: str = "smoke") -> Path:
    """A synthetic campaign folder with every smoke condition; returns its path."""
    rng = np.random.default_rng(20240501)
    root.mkdir(parents=True, exist_ok=True)
    spec_dir = root / "_specs"
    runs_state: list[dict[str, Any]] = []
    for i, run in enumerate(smoke_runs(seeds)):
        folder = root / run.case / run.run_id
        folder.mkdir(parents=True, exist_ok=True)
        spec_file = spec_dir / run.case / "spec.yaml"
        if with_specs and not spec_file.is_file():
            import yaml

            spec_file.parent.mkdir(parents=True, exist_ok=True)
            spec = dict(SPEC_TEMPLATE[run.case])
            spec["notes"] = [f"synthetic {run.case} spec for tests: not the experiment's parameters"]
            spec_file.write_text(yaml.safe_dump(spec, allow_unicode=True, sort_keys=False))
        monitors = _monitors_for(run, rng, folder)
        manifest = {
            "schema": 1, "case": run.case, "run_id": run.run_id, "tier": tier,
            "spec_file": str(spec_file), "spec_hash": f"sha256:{hash((run.case, 'spec')) & 0xFFFFFFFF:08x}",
            "conditions": run.conditions, "np": 1, "solver": "standin", "end_time": END_TIME,
            "averaging": AVERAGING, "monitors": monitors,
            "particle_types": _particle_types(run),
            "estimated_cost_s": 10.0 + i,
        }
        (folder / "run.json").write_text(json.dumps(manifest, indent=1))
        (folder / "timing.json").write_text(json.dumps({"dem_s": 6.0 + i, "gas_s": 3.0, "coupling_s": 1.0,
                                                       "io_s": 0.5, "peak_rss_mb": [210.0]}))
        runs_state.append({"case": run.case, "run_id": run.run_id, "state": "finished",
                           "wall_time_s": 10.5 + i, "exit_status": 0, "host": SYNTHETIC_HOST})
    manifest = {
        "tier": tier, "git_commit": "0123456789abcdef", "git_dirty": False,
        "versions": {"openfoam": "1912.200626-2", "liggghts": "3.8.0+repack1-8", "openmpi-bin": "4.1.4-3"},
        "host": SYNTHETIC_HOST, "cores": 2,
        "start_time": "2024-05-01T10:00:00+00:00", "end_time": "2024-05-01T10:05:00+00:00",
        "runs": runs_state,
    }
    (root / "campaign.json").write_text(json.dumps(manifest, indent=1))
    # A machine calibration as harness/calibration.py writes it (the number is made up).
    calibration = {"schema": 1, "hosts": {SYNTHETIC_HOST: {
        "host": SYNTHETIC_HOST, "workload": "synthetic", "calibration_s": 2.0,
        "measured": "2024-05-01T09:59:00+00:00", "copies": 2, "repeats": 3,
        "liggghts_s": [1.0, 1.0, 1.0], "icofoam_s": [1.0, 1.0, 1.0]}}}
    (root / "calibration.json").write_text(json.dumps(calibration, indent=1))
    return root


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python -m report.synthetic OUT_DIR")
    print(write_campaign(Path(sys.argv[1])))
