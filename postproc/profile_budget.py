"""A simulated profile's V&V 20 budget at the experiment's points (issue 19).

Takes results.json quantities (base run; optionally the coarse-mesh run and one variant
run per uncertain input, from a study) and the experimental profile, brings every
simulated array to the experimental abscissae by linear interpolation (as the agreement
figures do, postproc/agreement.py; points outside the simulated range are left out, not
extrapolated) and builds the postproc/validation_budget.py budget. A term that cannot be
computed yet (no coarse-mesh run, an input without a study variant, a quantity without
experiment uncertainties) is named in ``missing``, so the u_val it gives is a lower bound.

``python -m postproc.profile_budget RESULTS.json --case-dir cases/muller`` prints the
per-profile table of a results.json (base runs only: u_num from the sampling, u_D).
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from postproc import validation_budget as vb
from postproc.uncertainty_tables import (
    ExperimentUncertaintyTable,
    InputUncertaintyTable,
    QuantityExperimentUncertainty,
    load_experiment_uncertainty,
    load_input_uncertainty,
)

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class SimulatedProfile:
    """A results.json profile: monitor abscissae, mean, 95 % CI half-width, batches per point."""

    x: FloatArray
    mean: FloatArray
    ci95: FloatArray
    n_batches: FloatArray

    @classmethod
    def from_quantity(cls, q: Mapping[str, Any]) -> "SimulatedProfile":
        def arr(key: str) -> FloatArray:
            return np.array([np.nan if v is None else v for v in q[key]], dtype=float)

        diagnostics = q.get("diagnostics") or []
        n = np.array([d.get("n_batches", np.nan) for d in diagnostics], dtype=float)
        return cls(arr("x"), arr("mean"), arr("ci95"), n)

    def standard_uncertainty(self) -> FloatArray:
        return vb.sampling_standard_uncertainty(self.ci95, self.n_batches)

    def at(self, x: ArrayLike, values: ArrayLike | None = None) -> FloatArray:
        """``values`` (default: the mean) at x, linear between the monitor points; nan
        outside their range and where a neighbour is nan."""
        v = self.mean if values is None else np.asarray(values, dtype=float)
        xs = np.asarray(x, dtype=float)
        ok = np.isfinite(v)
        if ok.sum() < 2:
            return np.full(xs.shape, np.nan)
        out = np.interp(xs, self.x[ok], v[ok])
        return np.where((xs >= self.x[ok].min()) & (xs <= self.x[ok].max()), out, np.nan)


@dataclass(frozen=True)
class GridStudy:
    """The coarse-mesh run of a two-grid study; the base run is the fine one."""

    coarse: SimulatedProfile
    refinement_ratio: float  # h_coarse / h_fine
    order: float = vb.SOLVER_FORMAL_ORDER  # assumed, two grids cannot give it (see that constant)
    safety_factor: float = vb.TWO_GRID_SAFETY_FACTOR
    coverage_factor: float = vb.GRID_COVERAGE_FACTOR


@dataclass(frozen=True)
class InputVariant:
    """One study variant that moves one uncertain input by ``step`` (variant - base)."""

    name: str
    variant: SimulatedProfile
    step: float
    standard_uncertainty: float


@dataclass(frozen=True)
class ExperimentProfile:
    x: FloatArray
    value: FloatArray


def experiment_terms(exp: ExperimentProfile, u: QuantityExperimentUncertainty,
                     x_axis_span: float) -> dict[str, FloatArray]:
    """u_D's terms at the experimental points: voxel box-average error and digitisation."""
    curvature = vb.profile_curvature(exp.x, exp.value)
    u_x = vb.regular_pitch_scatter(exp.x) if u.x_abscissa_from == "pitch_scatter" else float(u.x_abscissa_from)
    u_value = u_x / x_axis_span * u.value_axis_span
    return {
        vb.VOXEL: np.abs(vb.box_average_error(u.voxel_width, curvature)),
        vb.DIGITISATION: vb.digitisation_standard_uncertainty(vb.profile_slope(exp.x, exp.value), u_x, u_value),
    }


def profile_budget(base: SimulatedProfile, exp: ExperimentProfile,
                   experiment_uncertainty: QuantityExperimentUncertainty | None, x_axis_span: float,
                   grid: GridStudy | None = None, inputs: Sequence[InputVariant] = (),
                   inputs_without_variant: Sequence[str] = (), missing: Sequence[str] = ()) -> vb.PointBudget:
    """The budget at the experimental points inside the simulated range. ``missing``: terms
    the caller could not compute, with its reasons (a grid term among them replaces the
    bare "grid" named when ``grid`` is None)."""
    s_all = base.at(exp.x)
    keep = np.isfinite(s_all)
    x = exp.x[keep]
    terms: dict[str, FloatArray] = {vb.SAMPLING: base.at(x, base.standard_uncertainty())}
    missing_terms: list[str] = []
    if grid is not None:
        gci = vb.grid_convergence_index(base.at(x), grid.coarse.at(x), grid.refinement_ratio, grid.order,
                                        grid.safety_factor)
        terms[vb.GRID] = vb.grid_standard_uncertainty(gci, grid.coverage_factor)
    elif not any(m.startswith(vb.GRID) for m in missing):
        missing_terms.append(vb.GRID)
    for iv in inputs:
        theta = vb.sensitivity_coefficient(iv.variant.at(x), base.at(x), iv.step)
        terms[f"input:{iv.name}"] = vb.input_standard_uncertainty(theta, iv.standard_uncertainty)
    missing_terms += [f"input:{name}" for name in inputs_without_variant]
    if experiment_uncertainty is not None:
        for name, t in experiment_terms(exp, experiment_uncertainty, x_axis_span).items():
            terms[name] = t[keep]
    else:
        missing_terms += [vb.VOXEL, vb.DIGITISATION]
    return vb.point_budget(x, s_all[keep], exp.value[keep], terms, [*missing_terms, *missing])


def base_run_budgets(results: Mapping[str, Any], inputs: InputUncertaintyTable,
                     experiment: ExperimentUncertaintyTable,
                     read_experiment: Any = None) -> list[tuple[dict[str, Any], vb.PointBudget]]:
    """The budget of every profile of a results.json with an experiment block, from the
    base runs alone: u_num from the sampling, u_D; no grid and no input term (named missing).

    ``read_experiment(run, quantity) -> ExperimentProfile | None`` reads the data file
    (default: the x and value the experiment block carries)."""
    out = []
    for run in results.get("runs", []):
        for q in run.get("quantities", []):
            block = q.get("experiment")
            if q.get("kind") != "profile" or not block or q.get("statistic") != "mean":
                continue
            exp = read_experiment(run, q) if read_experiment is not None else ExperimentProfile(
                np.asarray(block["x"], dtype=float), np.asarray(block["value"], dtype=float))
            if exp is None:
                continue
            budget = profile_budget(SimulatedProfile.from_quantity(q), exp, experiment.quantities.get(q["quantity"]),
                                    experiment.x_axis_span,
                                    inputs_without_variant=[i.name for i in inputs.inputs])
            label = {"case": run.get("case"), "run": run.get("run_id"), "quantity": q["name"],
                     "experiment_file": block.get("file")}
            out.append((label, budget))
    return out


def data_file_reader(data_root: Path | None) -> Any:
    """Read the data file of a quantity through the harness's data reading (agreement.py)."""
    from postproc import agreement

    def read(run: Mapping[str, Any], q: Mapping[str, Any]) -> ExperimentProfile | None:
        found = agreement.find_experiment(run["case"], q["quantity"], run["run_id"], run.get("conditions") or {},
                                          q.get("elevation"), root=data_root)
        return None if found is None else ExperimentProfile(found.x, found.value)

    return read


def _fmt(v: float | None, digits: int = 4) -> str:
    return "-" if v is None else f"{v:.{digits}f}"


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m postproc.profile_budget", description=__doc__.splitlines()[0])
    parser.add_argument("results", type=Path)
    parser.add_argument("--case-dir", type=Path, required=True, help="holds input_uncertainty.yaml and experiment_uncertainty.yaml")
    parser.add_argument("--json", action="store_true", help="the per-profile and per-point rows as JSON")
    args = parser.parse_args(argv)
    from postproc.agreement import data_dir

    results = json.loads(args.results.read_text())
    budgets = base_run_budgets(results, load_input_uncertainty(args.case_dir / "input_uncertainty.yaml"),
                               load_experiment_uncertainty(args.case_dir / "experiment_uncertainty.yaml"),
                               data_file_reader(data_dir()))
    rows = [vb.summary_row(label, vb.profile_summary(b)) for label, b in budgets]
    if args.json:
        json.dump([{"profile": r, "points": vb.point_rows(b)} for r, (_, b) in zip(rows, budgets)], sys.stdout,
                  indent=1, allow_nan=False)
        print()
        return 0
    print("| run | profile | points | RMS E | mean E | RMS u_val | |E| > 2 u_val | dominant term (share of u_val^2) | missing |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['run']} | {r['quantity']} | {r['n_points']} | {_fmt(r['rms_E'])} | {_fmt(r['mean_E'])} | "
              f"{_fmt(r['rms_u_val'])} | {r['n_unexplained']}/{r['n_points']} ({_fmt(r['share_unexplained'], 2)}) | "
              f"{r['dominant_term']} ({_fmt(r['dominant_share'], 2)}) | {', '.join(r['missing_terms'])} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
