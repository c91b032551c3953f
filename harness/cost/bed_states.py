"""Measured bed states for the cost model (`harness calibrate --bed-states-from CAMPAIGN`).

What the machine coefficients cannot know about a run is its bed: how many particle
pairs are in contact (a settled or defluidized bed about 2.4 per particle, a bubbling
bed 0.03-0.6, a spout almost none) and how fast the gas goes through it (the gas step
follows the interstitial speed). Both are read from a finished campaign run of the
same case and condition:

- contact pairs: Debian's LIGGGHTS counts them (harness.cost.workloads.count_contact_pairs) on
  the initial particles.data and on up to MAX_SAMPLES of the restarts the coupled
  solver wrote, evenly spread; the run's value is their time mean (trapezoids, the
  last count held to the end time);
- velocity factor: the one that reproduces the run's gas steps (timing.json
  n_gas_steps_kept of a resumed run, harness/execution/segments.py, else n_gas_steps) with the adjustable-step model (harness.cost.model.velocity_factor); none when
  maxDeltaT or a jet set the step;
- DEM work factor: the run's DEM seconds over its gas and coupling seconds (timing.json
  split), divided by the same ratio of the model at the run's own steps and pairs:
  what the model's DEM per particle-step and per pair-step miss of this bed (a spout
  rebuilds its neighbour lists often), with the machine's speed and load cancelled by
  the ratio; measured on one-rank runs only (on several, the gas seconds include
  waiting for the other ranks, which a loaded machine makes most of them).

The counting reads the campaign's files and writes only in a scratch folder, so a
finished campaign is not changed.
"""

from __future__ import annotations

import json
import tempfile
from collections.abc import Callable
from pathlib import Path

from contracts.run_manifest import read_run_manifest
from harness.cost.model import BedState, CostCoefficients, Work, core_seconds, velocity_factor
from harness.cost.workloads import count_contact_pairs, counting_folder, shortened
from harness.run_folder.generate import tier_runs
from harness.spec.derived import MAX_COURANT, ResolvedRun, first_delta_t, jet_speed, velocity_reached

MAX_SAMPLES = 8


def restart_times(run_dir: Path) -> list[tuple[float, Path]]:
    """(simulated time, file) of the run's LIGGGHTS restarts, in time order."""
    out = []
    for f in (run_dir / "dem" / "restart").glob("*.restart"):
        try:
            out.append((float(f.stem), f))
        except ValueError:
            continue  # not a time-named restart
    return sorted(out)


def evenly_spread(items: list[tuple[float, Path]], n: int) -> list[tuple[float, Path]]:
    """n of the items, evenly spread, always with the last."""
    if len(items) <= n:
        return items
    step = len(items) / n
    return [items[min(len(items) - 1, round((k + 1) * step) - 1)] for k in range(n)]


def time_mean(samples: list[tuple[float, float]], end_time: float) -> float:
    """Trapezoidal time mean of (t, value) samples over [t_0, end_time], the last
    value held from its time to end_time."""
    if len(samples) == 1 or end_time <= samples[0][0]:
        return samples[-1][1]
    area = sum(0.5 * (v0 + v1) * (t1 - t0) for (t0, v0), (t1, v1) in zip(samples, samples[1:]))
    area += samples[-1][1] * max(0.0, end_time - samples[-1][0])
    return area / (max(end_time, samples[-1][0]) - samples[0][0])


def dem_work_factor(c: CostCoefficients, r: ResolvedRun, timing: dict[str, float], pairs: float) -> float:
    """(measured DEM / measured gas + coupling) / (model DEM / model gas + coupling), at
    the run's measured steps and contact pairs."""
    model = core_seconds(c, Work(solver=r.spec.solver, np=int(timing.get("np", 1)), n_particles=r.n_particles,
                                 n_cells=r.n_cells, n_dem_steps=float(timing["n_dem_steps"]),
                                 n_gas_steps=float(timing.get("split_n_gas_steps") or timing["n_gas_steps"]),
                                 contact_pairs=pairs))
    measured_rest = float(timing["gas_s"]) + float(timing["coupling_s"])
    model_rest = model["gas"] + model["coupling"]
    if measured_rest <= 0 or model_rest <= 0 or model["dem"] <= 0:
        return 1.0
    return (float(timing["dem_s"]) / measured_rest) / (model["dem"] / model_rest)


def measure_run(run_dir: Path, r: ResolvedRun, scratch: Path, c: CostCoefficients) -> BedState:
    timing = json.loads((run_dir / "timing.json").read_text())
    folder = counting_folder(run_dir, scratch)
    samples = [(0.0, count_contact_pairs(folder, None))]  # particles.data: the bed at t = 0
    for t, f in evenly_spread(restart_times(run_dir), MAX_SAMPLES):
        samples.append((t, count_contact_pairs(folder, folder / "dem" / "restart" / f.name)))
    pairs = time_mean(samples, r.end_time)
    factor = velocity_factor(
        float(timing.get("n_gas_steps_kept") or timing["n_gas_steps"]), r.end_time, first_delta_t(r), r.max_delta_t, r.min_cell_size,
        velocity_reached(r.inlet_schedule, r.end_time),
        jet_speed(r), MAX_COURANT)
    return BedState(contact_pairs_per_particle=pairs / max(1, r.n_particles), courant_velocity_factor=factor,
                    dem_work_factor=dem_work_factor(c, r, timing, pairs) if int(timing.get("np", 1)) == 1 else None,
                    end_time=r.end_time, n_particles=r.n_particles,
                    source=str(run_dir.resolve()))


def measure_campaign(campaign: Path, c: CostCoefficients, log: Callable[[str], None] = print) -> dict[str, BedState]:
    """Bed states of every finished run (timing.json present) of a campaign folder,
    keyed "tier/case/run_id", the DEM work factor against coefficients c; runs whose spec no longer resolves to the same particle
    count are skipped with a message."""
    resolved: dict[tuple[str, str, str], ResolvedRun] = {}
    out: dict[str, BedState] = {}
    with tempfile.TemporaryDirectory(prefix="bed-states-") as tmp:
        for manifest_file in sorted(campaign.glob("*/*/run.json")):
            run_dir = manifest_file.parent
            m = read_run_manifest(run_dir)
            if m.tier is None or not (run_dir / "timing.json").is_file():
                log(f"[bed states] {run_dir}: not finished (no timing.json), skipped")
                continue
            if not any(k[0] == m.tier for k in resolved):
                resolved.update({(m.tier, r.case, r.run_id): r for _, r in tier_runs(m.tier)})
            r = resolved.get((m.tier, m.case, m.run_id))
            if r is None or (m.n_particles is not None and m.n_particles != r.n_particles):
                log(f"[bed states] {run_dir}: the spec no longer gives this run ({m.tier}/{m.case}/{m.run_id}), skipped")
                continue
            if m.end_time is not None and m.end_time != r.end_time:
                r = shortened(r, m.end_time)  # a calibration workload: its own end time and maxDeltaT
            key = f"{m.tier}/{m.case}/{m.run_id}"
            out[key] = state = measure_run(run_dir, r, Path(tmp) / key.replace("/", "_"), c)
            log(f"[bed states] {key}: {state.contact_pairs_per_particle:.3f} contact pairs per particle, velocity factor "
                + ("none (maxDeltaT or jet)" if state.courant_velocity_factor is None else f"{state.courant_velocity_factor:.2f}")
                + ", DEM work factor " + ("not measured (several ranks)" if state.dem_work_factor is None
                                          else f"{state.dem_work_factor:.2f}"))
    return out
