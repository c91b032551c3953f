"""The V&V 20 budget of a study's base profiles, with the terms the study's runs give (issue 19).

postproc/profile_budget.py builds one profile's budget from whatever runs it is handed;
this module finds those runs in a parameter study (contracts/RESULTS.md, "Per study"):

- the **grid** term from the variant that changes the mesh (`mesh.cells`, and nothing
  else but monitor boxes adapted to it): a two-grid GCI, the refinement ratio the base
  mesh's cells over the variant's, which must be the same on every axis (Roache's ratio
  r is one number; a mesh coarsened unevenly is refused with the axes named);
- one **input** term per uncertain input of `cases/<case>/input_uncertainty.yaml` that has
  a study step: the variant whose overrides touch exactly that input's spec keys and set
  them all to its `study_step_to` (the one-sided difference of V&V 20 section 4);
- u_D from `cases/<case>/experiment_uncertainty.yaml`.

A variant that is none of these (a second drag law, a longer average) is no term of the
budget: a drag law is a choice of model, not an uncertain input with a distribution, and
a longer average checks the sampling term itself. Such variants are listed as
``not_in_budget`` with the reason. A term whose variant run is missing or unfinished is
named missing, so its u_val is a lower bound and says so.

``python -m postproc.study_budget CAMPAIGN --case-dir cases/muller [--base RESULTS.json]``
writes ``<campaign>/study_budget.json`` and prints the per-profile table.
"""

from __future__ import annotations

import argparse
import math
import re
import sys
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np
import yaml

from contracts.results import RESULTS_JSON, to_json_safe, write_json_atomic
from postproc import validation_budget as vb
from postproc.profile_budget import (
    ExperimentProfile,
    GridStudy,
    InputVariant,
    SimulatedProfile,
    data_file_reader,
    profile_budget,
)
from postproc.study_results import _read_json, _run_of, base_from_file
from postproc.uncertainty_tables import (
    ExperimentUncertaintyTable,
    InputUncertaintyTable,
    UncertainInput,
    load_experiment_uncertainty,
    load_input_uncertainty,
)

STUDY_BUDGET_JSON = "study_budget.json"
STUDY_BUDGET_SCHEMA = 1
MESH_KEY = "mesh.cells"
ExperimentReader = Callable[[Mapping[str, Any], Mapping[str, Any]], "ExperimentProfile | None"]


class StudyBudgetError(ValueError):
    pass


def spec_key(override_path: str) -> str:
    """An override path without its list selectors: `contact.pairs[*].friction` -> `contact.pairs.friction`."""
    return re.sub(r"\[[^\]]*\]", "", override_path)


def refinement_ratio(base_cells: Sequence[int], coarse_cells: Sequence[int], variant: str) -> float:
    """Roache's r = h_coarse / h_fine = cells_fine / cells_coarse, one value on every axis."""
    if len(base_cells) != len(coarse_cells):
        raise StudyBudgetError(f"variant {variant}: mesh.cells {list(coarse_cells)} has another number of axes "
                               f"than the base mesh {list(base_cells)}")
    ratios = [b / c for b, c in zip(base_cells, coarse_cells)]
    if any(not math.isclose(r, ratios[0], rel_tol=1e-9) for r in ratios):
        raise StudyBudgetError(f"variant {variant}: the mesh {list(coarse_cells)} is not an even coarsening of "
                               f"{list(base_cells)} (ratios {', '.join(f'{r:g}' for r in ratios)} by axis): "
                               "a two-grid GCI needs one refinement ratio")
    if ratios[0] <= 1.0:
        raise StudyBudgetError(f"variant {variant}: mesh {list(coarse_cells)} is not coarser than {list(base_cells)}")
    return ratios[0]


def is_grid_variant(overrides: Mapping[str, Any]) -> bool:
    """A variant that changes the mesh and nothing but monitor boxes fitted to it."""
    keys = {spec_key(k) for k in overrides}
    return MESH_KEY in keys and all(k == MESH_KEY or k.startswith("monitors.") for k in keys)


def moves_only(overrides: Mapping[str, Any], uncertain: UncertainInput) -> bool:
    """The variant sets exactly this input's spec keys, each to its study value."""
    if uncertain.study_step_to is None or not overrides:
        return False
    if {spec_key(k) for k in overrides} != set(uncertain.spec_keys):
        return False
    return all(isinstance(v, (int, float)) and math.isclose(float(v), uncertain.study_step_to, rel_tol=1e-12)
               for v in overrides.values())


def budget_plan(variants: Sequence[Mapping[str, Any]], inputs: InputUncertaintyTable,
                base_cells: Sequence[int]) -> dict[str, Any]:
    """Which variant gives which term: {"grid": {...} | None, "inputs": {name: variant id},
    "inputs_without_variant": [...], "not_in_budget": [{variant, reason}]}."""
    grid: dict[str, Any] | None = None
    by_input: dict[str, str] = {}
    other = []
    for v in variants:
        overrides = v.get("overrides") or {}
        if is_grid_variant(overrides):
            if grid is not None:
                raise StudyBudgetError(f"two mesh variants ({grid['variant']}, {v['id']}): a two-grid budget takes one")
            cells = list(next(value for k, value in overrides.items() if spec_key(k) == MESH_KEY))
            grid = {"variant": v["id"], "cells": cells,
                    "refinement_ratio": refinement_ratio(base_cells, cells, v["id"])}
            continue
        matched = [u.name for u in inputs.inputs if moves_only(overrides, u)]
        if matched:
            if matched[0] in by_input:
                raise StudyBudgetError(f"two variants ({by_input[matched[0]]}, {v['id']}) step input {matched[0]}")
            by_input[matched[0]] = v["id"]
        else:
            other.append({"variant": v["id"], "reason": "changes no single uncertain input of the input table "
                          "and not the mesh alone (a model choice or a check of the sampling): shown, not a budget term"})
    return {"grid": grid, "inputs": by_input,
            "inputs_without_variant": [u.name for u in inputs.inputs if u.name not in by_input],
            "not_in_budget": other}


def _finished_quantity(run: Mapping[str, Any] | None, name: str) -> Mapping[str, Any] | None:
    if run is None or run.get("state") not in (None, "finished"):
        return None
    return next((q for q in run.get("quantities", []) if q.get("name") == name), None)


def study_budgets(study: Mapping[str, Any], runs: Sequence[Mapping[str, Any]], base_run: Mapping[str, Any],
                  base_cells: Sequence[int], inputs: InputUncertaintyTable, experiment: ExperimentUncertaintyTable,
                  read_experiment: ExperimentReader | None = None) -> dict[str, Any]:
    """Per profile of the base run compared with an experiment: the budget with the
    study's grid and input terms where their runs finished (contracts/RESULTS.md, "Per study")."""
    plan = budget_plan(study["variants"], inputs, base_cells)
    case = study["case"]
    profiles = []
    for q in base_run.get("quantities", []):
        block = q.get("experiment")
        if q.get("kind") != "profile" or q.get("statistic") != "mean" or not block:
            continue
        exp = read_experiment(base_run, q) if read_experiment is not None else ExperimentProfile(
            np.asarray(block["x"], dtype=float), np.asarray(block["value"], dtype=float))
        if exp is None:
            continue
        missing: list[str] = []
        used: dict[str, str] = {}
        grid = None
        if plan["grid"] is not None:
            coarse = _finished_quantity(_run_of(runs, case, plan["grid"]["variant"]), q["name"])
            if coarse is None:
                missing.append(f"{vb.GRID} (run {plan['grid']['variant']} not finished)")
            else:
                grid = GridStudy(SimulatedProfile.from_quantity(coarse), plan["grid"]["refinement_ratio"])
                used[vb.GRID] = plan["grid"]["variant"]
        else:
            missing.append(f"{vb.GRID} (no mesh variant)")
        input_variants = []
        for name, vid in plan["inputs"].items():
            vq = _finished_quantity(_run_of(runs, case, vid), q["name"])
            u = inputs.by_name(name)
            if vq is None:
                missing.append(f"input:{name} (run {vid} not finished)")
                continue
            assert u.study_step is not None
            input_variants.append(InputVariant(name, SimulatedProfile.from_quantity(vq), u.study_step,
                                               u.standard_uncertainty))
            used[f"input:{name}"] = vid
        budget = profile_budget(SimulatedProfile.from_quantity(q), exp, experiment.quantities.get(q["quantity"]),
                                experiment.x_axis_span, grid, input_variants,
                                [f"{n} (no study variant)" for n in plan["inputs_without_variant"]], missing)
        label = {"case": case, "run": base_run.get("run_id"), "quantity": q["name"],
                 "experiment_file": block.get("file"), "terms_from": used}
        profiles.append({"profile": vb.summary_row(label, vb.profile_summary(budget)),
                         "points": vb.point_rows(budget)})
    return to_json_safe({
        "schema": STUDY_BUDGET_SCHEMA, "study": study.get("name"), "case": case, "tier": study.get("tier"),
        "base": {"run_id": base_run.get("run_id"), "run_dir": base_run.get("run_dir"),
                 "spec_hash": base_run.get("spec_hash")},
        "plan": plan,
        "methods": {
            "E": "S - D at the experiment's points inside the simulated range (V&V 20-2009 eq. 1-5-1)",
            "u_val": "sqrt(u_num^2 + u_input^2 + u_D^2) (eq. 1-5-10)",
            "sampling": "the base run's 95 % CI / t(0.975, n_batches - 1)",
            "grid": (f"two-grid GCI = Fs |f_fine - f_coarse| / (r^p - 1), Fs {vb.TWO_GRID_SAFETY_FACTOR:g} "
                     f"(Roache 1998 ch. 5), p {vb.SOLVER_FORMAL_ORDER:g} assumed, u_grid = GCI / "
                     f"{vb.GRID_COVERAGE_FACTOR:g}"),
            "input": "|dS/dX| u_X, dS/dX = (variant - base) / step (V&V 20-2009 section 4)",
            "interval": f"E +/- {vb.VALIDATION_COVERAGE_FACTOR:g} u_val; unexplained where |E| > "
                        f"{vb.VALIDATION_COVERAGE_FACTOR:g} u_val",
        },
        "profiles": profiles,
    })


# --- files --------------------------------------------------------------------------


def base_mesh_cells(case_dir: Path) -> list[int]:
    """The case spec's mesh.cells (cases/<case>/spec.yaml): the fine grid of the study."""
    spec = yaml.safe_load((case_dir / "spec.yaml").read_text())
    cells = (spec.get("mesh") or {}).get("cells") if isinstance(spec, dict) else None
    if not isinstance(cells, list) or not all(isinstance(c, int) for c in cells):
        raise StudyBudgetError(f"{case_dir / 'spec.yaml'}: no mesh.cells list of integers")
    return cells


def write_study_budget(campaign: Path, case_dir: Path, base_results: Path | None = None,
                       read_experiment: ExperimentReader | None = None) -> dict[str, Any]:
    """Read the study campaign (and the base from ``base_results`` if given), write study_budget.json."""
    manifest = _read_json(campaign / "campaign.json")
    study = manifest.get("study") if isinstance(manifest, dict) else None
    if not isinstance(study, dict):
        raise StudyBudgetError(f"{campaign / 'campaign.json'}: not a study's campaign (no `study`)")
    runs = _read_json(campaign / RESULTS_JSON).get("runs", [])
    base = base_from_file(base_results, study) if base_results is not None else _run_of(
        runs, study["case"], study["base"]["id"])
    if base is None:
        raise StudyBudgetError(f"{campaign}: no results of the base run {study['base']['id']} (give --base)")
    result = study_budgets(study, runs, base, base_mesh_cells(case_dir),
                           load_input_uncertainty(case_dir / "input_uncertainty.yaml"),
                           load_experiment_uncertainty(case_dir / "experiment_uncertainty.yaml"), read_experiment)
    write_json_atomic(campaign / STUDY_BUDGET_JSON, result)
    return result


def _fmt(v: Any, digits: int = 4) -> str:
    return "-" if not isinstance(v, (int, float)) else f"{v:.{digits}f}"


def format_table(result: Mapping[str, Any]) -> str:
    """Per profile: points, RMS E, RMS u_val, |E| > 2 u_val, the dominant term, the missing terms."""
    lines = ["| profile | points | RMS E | RMS u_val | |E| > 2 u_val | dominant term (share of u_val^2) | missing |",
             "|---|---|---|---|---|---|---|"]
    for entry in result["profiles"]:
        r = entry["profile"]
        lines.append(f"| {r['run']} {r['quantity']} | {r['n_points']} | {_fmt(r['rms_E'])} | {_fmt(r['rms_u_val'])} | "
                     f"{r['n_unexplained']}/{r['n_points']} | {r['dominant_term']} ({_fmt(r['dominant_share'], 2)}) | "
                     f"{', '.join(r['missing_terms']) or '-'} |")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m postproc.study_budget", description=__doc__.splitlines()[0])
    parser.add_argument("campaign", type=Path, help="the study's campaign folder (campaign.json, results.json)")
    parser.add_argument("--case-dir", type=Path, required=True,
                        help="cases/<case>: spec.yaml, input_uncertainty.yaml, experiment_uncertainty.yaml")
    parser.add_argument("--base", type=Path, help="a results.json holding the base run (e.g. a committed baseline)")
    args = parser.parse_args(argv)
    from postproc.agreement import data_dir

    try:
        result = write_study_budget(args.campaign, args.case_dir, args.base, data_file_reader(data_dir()))
    except (StudyBudgetError, ValueError) as err:
        print(f"study-budget: {err}", file=sys.stderr)
        return 2
    print(format_table(result))
    print(f"study-budget: wrote {args.campaign / STUDY_BUDGET_JSON}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
