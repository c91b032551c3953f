"""The study's V&V 20 budget (postproc/study_budget.py): the right variant gives the right
term, with the closed-form values of the grid and input terms on planted differences."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from postproc import study_budget as sb
from postproc import validation_budget as vb
from postproc.uncertainty_tables import load_experiment_uncertainty, load_input_uncertainty

REPO_ROOT = Path(__file__).resolve().parent.parent
MULLER = REPO_ROOT / "cases" / "muller"
INPUTS = load_input_uncertainty(MULLER / "input_uncertainty.yaml")
EXPERIMENT = load_experiment_uncertainty(MULLER / "experiment_uncertainty.yaml")
BASE_CELLS = sb.base_mesh_cells(MULLER)


def _study() -> dict[str, Any]:
    raw = yaml.safe_load((MULLER / "studies" / "sensitivity.yaml").read_text())
    return {"name": raw["study"], "case": raw["case"], "tier": raw["tier"], "base": {"id": raw["base"]["run"]},
            "base_run": raw["base"]["run"], "variants": raw["variants"]}


def _base_run() -> dict[str, Any]:
    """The committed validation baseline's Müller U0.9 run (full bed, with experiment blocks)."""
    results = json.loads((REPO_ROOT / "cases" / "baselines" / "validation" / "results.json").read_text())
    return next(r for r in results["runs"] if r["case"] == "muller" and r["run_id"] == "U0.9")


def _shifted(base: dict[str, Any], run_id: str, shift: float, state: str = "finished") -> dict[str, Any]:
    run = copy.deepcopy(base)
    run.update(run_id=run_id, state=state)
    for q in run["quantities"]:
        if q["kind"] == "profile":
            q["mean"] = [None if v is None else v + shift for v in q["mean"]]
    return run


def test_the_plan_of_the_muller_study() -> None:
    plan = sb.budget_plan(_study()["variants"], INPUTS, BASE_CELLS)
    assert plan["grid"] == {"variant": "mesh16x64x4", "cells": [16, 64, 4], "refinement_ratio": 2.0}
    assert plan["inputs"] == {"friction": "friction0.3", "restitution": "restitution0.85"}
    assert plan["inputs_without_variant"] == ["particle_diameter"]
    assert [o["variant"] for o in plan["not_in_budget"]] == ["drag_beetstra", "averaging_x2"]


def test_an_uneven_coarsening_is_refused() -> None:
    variants = [{"id": "coarse", "overrides": {"mesh.cells": [16, 64, 8]}}]
    with pytest.raises(sb.StudyBudgetError, match=r"not an even coarsening .* \(ratios 2, 2, 1 by axis\)"):
        sb.budget_plan(variants, INPUTS, BASE_CELLS)


def test_a_variant_moving_two_inputs_is_no_input_term() -> None:
    variants = [{"id": "both", "overrides": {"contact.pairs[*].friction": 0.3, "contact.pairs[*].restitution": 0.85}},
                {"id": "friction0.2", "overrides": {"contact.pairs[*].friction": 0.2}}]  # not the table's step
    plan = sb.budget_plan(variants, INPUTS, BASE_CELLS)
    assert plan["inputs"] == {} and [o["variant"] for o in plan["not_in_budget"]] == ["both", "friction0.2"]


def test_grid_and_input_terms_from_planted_differences() -> None:
    """A coarse run 0.01 above the base: u_grid = Fs |d| / (r^p - 1) / k = 3 * 0.01 / 1 / 2 = 0.015 at
    every point; friction 0.02 above with step 0.2: u = (0.02 / 0.2) * 0.087 = 0.0087; restitution
    0.005 below with step -0.1: u = 0.05 * 0.043 = 0.00215."""
    base = _base_run()
    runs = [_shifted(base, "mesh16x64x4", 0.01), _shifted(base, "friction0.3", 0.02),
            _shifted(base, "restitution0.85", -0.005)]
    result = sb.study_budgets(_study(), runs, base, BASE_CELLS, INPUTS, EXPERIMENT)
    profiles = {p["profile"]["quantity"]: p for p in result["profiles"]}
    assert set(profiles) == {"void_fraction_y16.5", "void_fraction_y31.625", "particle_vertical_velocity_y15.125",
                             "particle_vertical_velocity_y24.75", "particle_vertical_velocity_y34.375"}
    eps = profiles["void_fraction_y16.5"]
    assert eps["profile"]["terms_from"] == {"grid": "mesh16x64x4", "input:friction": "friction0.3",
                                            "input:restitution": "restitution0.85"}
    assert eps["profile"]["missing_terms"] == ["input:particle_diameter (no study variant)"]
    points = eps["points"]
    assert len(points) == 21  # the experiment's points inside the simulated range
    for p in points:
        assert p["u_grid"] == pytest.approx(0.015, rel=1e-9)
        assert p["u_input:friction"] == pytest.approx(0.0087, rel=1e-9)
        assert p["u_input:restitution"] == pytest.approx(0.00215, rel=1e-9)
        u_input = np.hypot(0.0087, 0.00215)
        assert p["u_input"] == pytest.approx(u_input, rel=1e-9)
        assert p["u_num"] == pytest.approx(np.hypot(p["u_sampling"], 0.015), rel=1e-9)
        assert p["u_val"] == pytest.approx(np.sqrt(p["u_num"] ** 2 + u_input**2 + p["u_D"] ** 2), rel=1e-9)
        assert p["unexplained"] == (abs(p["E"]) > 2 * p["u_val"])


def test_an_unfinished_variant_is_a_missing_term() -> None:
    base = _base_run()
    runs = [_shifted(base, "mesh16x64x4", 0.01, state="running"), _shifted(base, "friction0.3", 0.02)]
    result = sb.study_budgets(_study(), runs, base, BASE_CELLS, INPUTS, EXPERIMENT)
    missing = result["profiles"][0]["profile"]["missing_terms"]
    assert missing == ["input:particle_diameter (no study variant)", "grid (run mesh16x64x4 not finished)",
                       "input:restitution (run restitution0.85 not finished)"]
    assert "u_grid" not in result["profiles"][0]["points"][0]


def test_the_command_writes_the_budget(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    base = _base_run()
    (tmp_path / "campaign.json").write_text(json.dumps({"study": _study()}))
    (tmp_path / "results.json").write_text(json.dumps({"runs": [base, _shifted(base, "mesh16x64x4", 0.01)]}))
    result = sb.write_study_budget(tmp_path, MULLER)
    assert json.loads((tmp_path / sb.STUDY_BUDGET_JSON).read_text()) == result
    assert "| U0.9 void_fraction_y16.5 | 21 |" in sb.format_table(result)
    (tmp_path / "campaign.json").write_text(json.dumps({"runs": []}))
    assert sb.main([str(tmp_path), "--case-dir", str(MULLER)]) == 2
    assert "not a study's campaign" in capsys.readouterr().err
