"""results.json of one run folder (contracts/RESULTS.md) from run.json and the monitor CSVs."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Callable

import numpy as np

from contracts.results import RESULTS_JSON, RESULTS_SCHEMA, to_json_safe, write_json_atomic
from postproc import agreement
from postproc.curve_band import METHOD as CURVE_BAND_METHOD, band_warnings, curve_band
from postproc.energy_balance import METHOD as ENERGY_BALANCE_METHOD, THERMAL_LOG, energy_balance, outlet_temperature
from postproc.monitors import (
    Monitor,
    MonitorProblem,
    RunManifest,
    box_x_centres,
    indexed_columns,
    read_manifest,
    read_monitor,
    velocity_with_empty_as_nan,
)
from postproc.nobm import CORRELATION_CRITERION, MIN_BATCHES, AveragingProtocol, NobmEstimate, nobm
from postproc.segregation import segregation_index, small_mass_fraction

METHODS = {
    "nobm": "drop averaging.discard, split the next n_batches x batch_length seconds into equal batches by time, "
            "mean of each batch over its valid samples; report the mean of batch means and the half-width "
            "t(0.975, B-1) s_B/sqrt(B) over the B batches with data (report chapter 2)",
    "fluctuation": "statistic 'std': per batch the sample standard deviation of the monitor-averaged value, "
                   "then NOBM over the batch standard deviations",
    "missing_samples": "nan samples (no particle in the region; n_k == 0) are excluded and counted in n_excluded_empty",
    "warnings": f"fewer than {MIN_BATCHES} batches with data; batches without data; batches with under half the "
                f"nominal samples; batch means that look correlated: {CORRELATION_CRITERION}",
    "agreement": "only for runs of a tier comparable with the experiment (run.json comparable_with_experiment); "
                 "simulated mean and CI linearly interpolated to the experimental abscissae inside the simulated range; "
                 "rms_difference and mean_bias of (simulation - experiment value); fraction_inside_ci = share of points "
                 "whose simulated 95 % CI overlaps the experimental interval (uncertainty or envelope; the bare value "
                 "when the file gives none)",
    "curve_band": CURVE_BAND_METHOD,
    "energy_balance": ENERGY_BALANCE_METHOD,
    "segregation_index": "s = (S-1)/(S_max-1), S = ybar_small/ybar_large, S_max = (2-X_1)/(1-X_1) (report eqs. 3-4), "
                         "X_1 from particle counts, diameters and densities in run.json",
}

UNITS = {
    "void_fraction": "-",
    "particle_vertical_velocity": "m/s",
    "particle_vertical_velocity_std": "m/s",
    "particle_vertical_velocity_visit_weighted": "m/s",
    "particle_mean_height": "m",
    "segregation_index": "-",
    "particle_temperature": "K",
    "gas_outlet_temperature": "K",
}


def protocol_of(manifest: RunManifest, last_time: float | None) -> AveragingProtocol | None:
    """The averaging protocol of run.json; n_batches from the run length when absent."""
    avg = manifest.averaging
    if avg is None:
        return None
    n = avg.n_batches
    if n is None:
        end = manifest.end_time if manifest.end_time is not None else last_time
        if end is None:
            return None
        n = max(int(math.floor((end - avg.discard) / avg.batch_length + 1e-9)), 1)
    return AveragingProtocol(discard=avg.discard, batch_length=avg.batch_length, n_batches=n)


def _inputs(manifest: RunManifest, monitor: Monitor, columns: list[str], protocol: AveragingProtocol | None, **extra: Any) -> dict[str, Any]:
    out: dict[str, Any] = {"monitor": monitor.file, "columns": columns, "interval": monitor.interval}
    if protocol is not None:
        out.update(discard=protocol.discard, batch_length=protocol.batch_length, n_batches=protocol.n_batches)
    out.update(extra)
    return out


def _name(quantity: str, monitor: Monitor, taken: set[str]) -> str:
    """Stable name: quantity plus elevation in mm (void_fraction_y16.5), else plus monitor name."""
    name = f"{quantity}_y{monitor.elevation * 1e3:g}" if monitor.elevation is not None else f"{quantity}_{monitor.name}"
    if name in taken:
        name = f"{quantity}_{monitor.name}"
    taken.add(name)
    return name


def _nobm_quantity(
    name: str, quantity: str, monitor: Monitor, estimates: list[NobmEstimate], inputs: dict[str, Any], statistic: str
) -> dict[str, Any]:
    x = box_x_centres(monitor)
    q: dict[str, Any] = {"name": name, "quantity": quantity, "unit": UNITS.get(quantity, "-"), "statistic": statistic}
    if len(estimates) == 1 and (x is None or len(x) == 1) and monitor.x_centres is None:
        q.update(kind="scalar", mean=estimates[0].mean, ci95=estimates[0].ci95)
    else:
        q.update(kind="profile", x=x, mean=[e.mean for e in estimates], ci95=[e.ci95 for e in estimates])
    if monitor.elevation is not None:
        q["elevation"] = monitor.elevation
    q["diagnostics"] = [e.diagnostics() for e in estimates]
    q["inputs"] = inputs
    return q


def _void_fraction(manifest, monitor, frame, protocol, taken):
    cols = indexed_columns(frame, "eps")
    if protocol is None:
        return [], ["no averaging protocol in run.json: void fraction not averaged"]
    values = frame[cols].to_numpy(dtype=float)
    est = nobm(frame["time"].to_numpy(), values, protocol, monitor.interval)
    quantity = "void_fraction"  # canonical name whatever the spec calls it (kept in inputs)
    name = _name(quantity, monitor, taken)
    inputs = _inputs(manifest, monitor, cols, protocol, monitor_quantity=monitor.quantity)
    return [_nobm_quantity(name, quantity, monitor, est, inputs, "mean")], void_fraction_nan_problems(monitor, cols, values)


def void_fraction_nan_problems(monitor: Monitor, columns: list[str], values: np.ndarray) -> list[str]:
    """A nan in a void-fraction monitor is a defect, never an empty box: every box holds
    gas, so eps is defined in every cell at every sample (unlike a Lagrangian box with
    no particle in it, whose velocity is missing). nobm leaves nan samples out of the
    batch means either way; this says that they were there."""
    bad = np.isnan(values)
    if not bad.any():
        return []
    rows = np.flatnonzero(bad.any(axis=1))
    boxes = [columns[j] for j in np.flatnonzero(bad.any(axis=0))]
    return [f"{monitor.name}: {monitor.file}: {int(bad.sum())} void-fraction sample(s) are nan in {len(rows)} "
            f"line(s), first line {int(rows[0]) + 2} ({', '.join(boxes[:5])}{', ...' if len(boxes) > 5 else ''}): "
            "a void fraction is never empty, so this is a solver or write defect; those samples are left out of "
            "the batch means"]


def _particle_velocity(manifest, monitor, frame, protocol, taken):
    """Mean and fluctuating (standard deviation) vertical velocity per box, NOBM CIs on both.

    The fluctuating part is the within-batch standard deviation of the monitor-averaged
    velocity, averaged over batches (report chapter 4, Link: each sample is the mean over
    the particles in the box at that time).
    """
    if protocol is None:
        return [], ["no averaging protocol in run.json: particle velocity not averaged"]
    cols, uy = velocity_with_empty_as_nan(frame, "uy")
    t = frame["time"].to_numpy()
    count_cols = [c.replace("uy_", "n_") for c in cols]
    counts = frame[count_cols].to_numpy(dtype=float) if all(c in frame for c in count_cols) else None
    variants = [("particle_vertical_velocity", "mean", None), ("particle_vertical_velocity_std", "std", None)]
    if counts is not None:
        # Closer to PEPT (one tracer averaged over its visits, report chapter 4 and
        # contracts/RESULTS.md, particleVelocity): every particle present counts once, so a sample weighs
        # as many particles as were in the box.
        variants.append(("particle_vertical_velocity_visit_weighted", "mean", counts))
    out = []
    for quantity, statistic, weights in variants:
        est = nobm(t, uy, protocol, monitor.interval, statistic=statistic, weights=weights)
        name = _name(quantity, monitor, taken)
        inputs = _inputs(manifest, monitor, cols, protocol, count_columns=count_cols,
                         empty_rule="n_k == 0 -> missing", monitor_quantity=monitor.quantity)
        if weights is not None:
            inputs["weights"] = "particle count n_k per sample"
        out.append(_nobm_quantity(name, quantity, monitor, est, inputs, "visit_weighted_mean" if weights is not None else statistic))
    return out, []


def _curve(name: str, quantity: str, t: np.ndarray, mean: np.ndarray, inputs: dict[str, Any],
           ci95: np.ndarray | None = None, **extra: Any) -> dict[str, Any]:
    return {
        "name": name, "kind": "curve", "quantity": quantity, "unit": UNITS.get(quantity, "-"),
        "t": t.tolist(), "mean": mean.tolist(), "ci95": None if ci95 is None else ci95.tolist(), **extra,
        "inputs": inputs,
    }


def batch_mean_curve(manifest: RunManifest, protocol: AveragingProtocol | None, curve: dict[str, Any],
                     time: np.ndarray, values: np.ndarray) -> list[dict[str, Any]]:
    """The curve's batch means with their 95 % band (postproc/curve_band.py) as the quantity
    `<curve name>_batch_means`, under averaging method "curve"; nothing under any other.
    ``time`` is the simulated time (the protocol's), the quantity's t the curve's axis."""
    if protocol is None or manifest.averaging is None or manifest.averaging.method != "curve":
        return []
    band = curve_band(time, values, protocol)
    origin = curve.get("time_origin") or 0.0
    ci = np.full(len(band.t_mid), np.nan if band.ci95 is None else band.ci95)
    ci[~np.isfinite(band.batch_means)] = np.nan
    extra = {k: curve[k] for k in ("field", "time_origin") if k in curve}
    inputs = {**curve["inputs"], "discard": protocol.discard, "batch_length": protocol.batch_length,
              "n_batches": protocol.n_batches, "curve": curve["name"]}
    return [_curve(f"{curve['name']}_batch_means", curve["quantity"], band.t_mid - origin, band.batch_means,
                   inputs, ci95=ci, statistic="batch_means", diagnostics=band.diagnostics(),
                   warnings=band_warnings(band), **extra)]


def reported_time_axis(manifest: RunManifest, monitor: Monitor, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, float | None]:
    """(kept samples, their time on the report's axis, origin): with a time origin (the
    monitor's, else run.json's) the samples before it are dropped and t becomes time -
    origin (Li-Janssen: t = 0 at 4 s; Goldschmidt: at the end of the 2 s settling)."""
    origin = monitor.time_origin if monitor.time_origin is not None else manifest.time_origin
    if origin is None:
        return np.ones(len(t), dtype=bool), t, None
    keep = t >= origin - 1e-9
    return keep, t[keep] - origin, origin


def _type_roles(manifest: RunManifest, monitor: Monitor) -> tuple[int, int]:
    """(small, large) particle types: monitor keys, else particle_types roles, else 1 and 2."""
    roles = {p.role: p.type for p in manifest.particle_types if p.role in ("small", "large")}
    small = monitor.small_type or roles.get("small", 1)
    large = monitor.large_type or roles.get("large", 2)
    return small, large


def _type_heights(manifest, monitor, frame, protocol, taken):
    """Mean height per type and the segregation index s(t) as curves on the report's
    time axis (reported_time_axis); the time mean of s by NOBM over run.json's
    averaging window, which is on the simulated time like every protocol."""
    problems: list[str] = []
    t = frame["time"].to_numpy()
    keep, t_reported, origin = reported_time_axis(manifest, monitor, t)
    axis = {} if origin is None else {"time_origin": origin}
    types = [int(c.split("_")[1]) for c in indexed_columns(frame, "ymean")]
    heights: dict[int, np.ndarray] = {}
    out = []
    for ty in types:
        y = frame[f"ymean_{ty}"].to_numpy(dtype=float, copy=True)
        if f"n_{ty}" in frame:
            y[frame[f"n_{ty}"].to_numpy(dtype=float) <= 0] = np.nan
        heights[ty] = y
        out.append(_curve(f"mean_height_type{ty}", "particle_mean_height", t_reported, y[keep],
                          _inputs(manifest, monitor, [f"n_{ty}", f"ymean_{ty}"], None), particle_type=ty, **axis))
    small, large = _type_roles(manifest, monitor)
    if small not in heights or large not in heights:
        problems.append(f"{monitor.name}: types {small} (small) and {large} (large) not both in {monitor.file}")
        return out, problems
    by_type = {p.type: p for p in manifest.particle_types}
    counts = {ty: float(by_type[ty].count) if ty in by_type and by_type[ty].count else float(np.nanmax(frame[f"n_{ty}"]))
              for ty in (small, large)}
    if not all(ty in by_type for ty in (small, large)):
        problems.append(f"{monitor.name}: run.json particle_types lacks diameter/density of types {small}, {large}")
        return out, problems
    x1 = small_mass_fraction(counts, {ty: by_type[ty].diameter for ty in counts},
                             {ty: by_type[ty].density for ty in counts}, small)
    s = segregation_index(heights[small], heights[large], x1)
    inputs = _inputs(manifest, monitor, [f"ymean_{small}", f"ymean_{large}"], None,
                     formula="s = (S-1)/(S_max-1), S = ybar_small/ybar_large, S_max = (2-X_1)/(1-X_1) (report eqs. 3-4)")
    out.append(_curve("segregation_index", "segregation_index", t_reported, s[keep], inputs,
                      small_type=small, large_type=large, small_mass_fraction=x1, **axis))
    if protocol is not None:
        est = nobm(t, s, protocol, monitor.interval)
        q = _nobm_quantity("segregation_index_time_mean", "segregation_index", monitor, est,
                           _inputs(manifest, monitor, [f"ymean_{small}", f"ymean_{large}"], protocol), "mean")
        q["kind"], q["mean"], q["ci95"] = "scalar", est[0].mean, est[0].ci95
        q.pop("x", None)
        out.append(q)
    return out, problems


def _scalar_mean(manifest, monitor, frame, protocol, taken):
    field = monitor.field or next((c[5:] for c in frame.columns if c.startswith("mean_")), "value")
    col = f"mean_{field}"
    if col not in frame:
        return [], [f"{monitor.name}: column {col} missing in {monitor.file}"]
    t = frame["time"].to_numpy()
    v = frame[col].to_numpy(dtype=float, copy=True)
    if "n" in frame:
        v[frame["n"].to_numpy(dtype=float) <= 0] = np.nan
    simulated_t, all_v = t, v
    keep, t, origin = reported_time_axis(manifest, monitor, t)
    v = v[keep]
    extra: dict[str, Any] = {"field": field}
    if origin is not None:
        extra["time_origin"] = origin
    quantity = f"particle_{field}"
    name = "mean_particle_" + field if monitor.elevation is None else _name(quantity, monitor, taken)
    if name in taken:
        name = f"{name}_{monitor.name}"
    taken.add(name)
    inputs = _inputs(manifest, monitor, ["n", col], None, monitor_quantity=monitor.quantity)
    curve = _curve(name, quantity, t, v, inputs, **extra)
    return [curve, *batch_mean_curve(manifest, protocol, curve, simulated_t, all_v)], []


def thermal_log_results(run_dir: Path, manifest: RunManifest, protocol: AveragingProtocol | None
                        ) -> tuple[list[dict[str, Any]], dict[str, Any] | None, list[MonitorProblem]]:
    """The outlet gas temperature curve and the energy balance of an ideal-gas run, from
    the solver's monitors/thermal.csv (postproc/energy_balance.py); nothing without that file."""
    path = run_dir / THERMAL_LOG
    if not path.is_file():
        return [], None, []
    table = read_monitor(path, THERMAL_LOG)
    if table.frame is None or table.frame.empty:
        return [], None, table.problems
    frame = table.frame
    quantities = []
    outlet = outlet_temperature(frame)
    if outlet is not None:
        t, value = outlet
        origin = manifest.time_origin
        keep = np.ones(len(t), dtype=bool) if origin is None else t >= origin - 1e-9
        extra: dict[str, Any] = {} if origin is None else {"time_origin": origin}
        inputs = {"monitor": THERMAL_LOG, "columns": ["outlet_gas_temperature"],
                  "formula": "mass-flow-weighted outlet gas temperature (area-weighted while nothing leaves)"}
        curve = _curve("outlet_gas_temperature", "gas_outlet_temperature", t[keep] - (origin or 0.0),
                       value[keep], inputs, **extra)
        quantities += [curve, *batch_mean_curve(manifest, protocol, curve, t, value)]
    return quantities, energy_balance(frame), table.problems


BUILDERS: dict[str, Callable[..., tuple[list[dict[str, Any]], list[str]]]] = {
    "gasVolumeFraction": _void_fraction,
    "particleVelocity": _particle_velocity,
    "particleTypeHeight": _type_heights,
    "particleScalarMean": _scalar_mean,
}


PIPELINE_CHECK = "pipeline check: not comparable with the experiment"


def attach_experiment(q: dict[str, Any], case: str, run_id: str, conditions: dict[str, Any],
                      extra_tags: tuple[str, ...] = (), root: Path | None = None, comparable: bool = False) -> None:
    """Add the "experiment" block when a data file for this quantity exists (agreement
    metrics only when the run's tier is comparable with the experiment)."""
    if q["kind"] == "scalar":
        return
    exp = agreement.find_experiment(case, q["quantity"], run_id, conditions, q.get("elevation"), extra_tags, root)
    if exp is None:
        return
    abscissa = q["x"] if q["kind"] == "profile" else q["t"]
    mean = [np.nan if v is None else v for v in q["mean"]]
    ci = None if q.get("ci95") is None else [np.nan if v is None else v for v in q["ci95"]]
    q["experiment"] = agreement.experiment_block(exp, abscissa, mean, ci, comparable)


def wall_time(run_dir: Path) -> float | None:
    """Total solver wall time from timing.json, when the solver wrote one."""
    path = run_dir / "timing.json"
    if not path.is_file():
        return None
    try:
        timing = json.loads(path.read_text())
    except json.JSONDecodeError:
        return None
    for key in ("wall_time_s", "total_s", "wall_s", "total"):
        if isinstance(timing.get(key), (int, float)):
            return float(timing[key])
    return None


def compute_run_results(run_dir: Path, data_root: Path | None = None) -> dict[str, Any]:
    """results.json content of one run folder (nothing written)."""
    run_dir = Path(run_dir)
    manifest = read_manifest(run_dir)
    quantities: list[dict[str, Any]] = []
    problems: list[str] = []
    monitor_problems: list[dict[str, Any]] = []  # structured: monitor, file, line, reason, action
    excluded: list[str] = []
    taken: set[str] = set()
    coverage: list[dict[str, Any]] = []  # per monitor read: its last sample time (postproc/completeness.py)

    def record(monitor: Monitor, problem: MonitorProblem) -> None:
        problems.append(problem.message(monitor.name))
        monitor_problems.append({"monitor": monitor.name, "file": problem.file, "line": problem.line,
                                 "reason": problem.reason,
                                 "action": "excluded" if problem.excluded else "line_dropped"})
        if problem.excluded and monitor.name not in excluded:
            excluded.append(monitor.name)

    for monitor in manifest.monitors:
        builder = BUILDERS.get(monitor.type)
        if builder is None:
            record(monitor, MonitorProblem(monitor.file, None, f"unknown monitor type {monitor.type!r}", True))
            continue
        path = run_dir / monitor.file
        if not path.is_file():
            record(monitor, MonitorProblem(monitor.file, None, "monitor file missing", True))
            continue
        try:
            table = read_monitor(path, monitor.file)
        except (OSError, ValueError) as err:
            record(monitor, MonitorProblem(monitor.file, None, f"cannot read it: {err}", True))
            continue
        for problem in table.problems:
            record(monitor, problem)
        frame = table.frame
        if frame is None:
            continue
        if frame.empty:
            record(monitor, MonitorProblem(monitor.file, None, "no samples", True))
            continue
        coverage.append({"monitor": monitor.name, "last_sample_time": float(frame["time"].iloc[-1]),
                         "interval": monitor.interval})
        protocol = protocol_of(manifest, float(frame["time"].iloc[-1]))
        qs, probs = builder(manifest, monitor, frame, protocol, taken)
        quantities += qs
        problems += probs
    thermal_quantities, balance, thermal_problems = thermal_log_results(
        run_dir, manifest, protocol_of(manifest, None))
    quantities += thermal_quantities
    for problem in thermal_problems:
        problems.append(problem.message("thermal log"))
    for q in quantities:
        attach_experiment(q, manifest.case, manifest.run_id, manifest.conditions, root=data_root,
                          comparable=manifest.comparable_with_experiment)
    root = data_root if data_root is not None else agreement.data_dir()
    return to_json_safe({
        "schema": RESULTS_SCHEMA,
        "case": manifest.case,
        "run_id": manifest.run_id,
        "tier": manifest.tier,
        "comparable_with_experiment": manifest.comparable_with_experiment,
        "agreement": "computed" if manifest.comparable_with_experiment else PIPELINE_CHECK,
        "spec_file": manifest.spec_file,
        "spec_hash": manifest.spec_hash,
        "conditions": manifest.conditions,
        "seed": manifest.seed,
        "replicate_group": manifest.replicate_group,
        "run_dir": str(run_dir),
        "wall_time_s": wall_time(run_dir),
        "end_time": manifest.end_time,
        "monitor_coverage": coverage,
        "averaging": None if manifest.averaging is None else manifest.averaging.model_dump(),
        "data_dir": None if root is None else str(root),
        "methods": METHODS,
        "quantities": quantities,
        **({} if balance is None else {"energy_balance": balance}),
        "problems": problems,
        "monitor_problems": monitor_problems,
        "excluded_monitors": excluded,
    })


def run_results(run_dir: Path, data_root: Path | None = None) -> dict[str, Any]:
    """Post-process one run folder and write <run_dir>/results.json; returns its content."""
    results = compute_run_results(run_dir, data_root)
    write_json_atomic(Path(run_dir) / RESULTS_JSON, results)
    return results
