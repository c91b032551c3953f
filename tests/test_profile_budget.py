"""A profile's V&V 20 budget from results.json quantities and the data (postproc/profile_budget.py)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from postproc import agreement
from postproc import profile_budget as pb
from postproc import validation_budget as vb
from postproc.uncertainty_tables import (
    UncertaintyFileError,
    load_experiment_uncertainty,
    load_input_uncertainty,
)

REPO = Path(__file__).resolve().parents[1]
MULLER = REPO / "cases" / "muller"
BASELINE = REPO / "cases" / "baselines" / "validation" / "results.json"


def _profile(x: np.ndarray, mean: np.ndarray, ci: float = 0.01) -> pb.SimulatedProfile:
    return pb.SimulatedProfile(x, mean, np.full(x.size, ci), np.full(x.size, 10.0))


def test_grid_and_input_terms_at_the_experimental_points() -> None:
    # simulated on 16 monitor points, compared at 5 experimental points inside and one outside
    xs = np.linspace(1.375e-3, 42.625e-3, 16)
    base = _profile(xs, 0.5 + 2.0 * xs)
    coarse = _profile(xs, 0.5 + 2.0 * xs + 0.01)  # coarse mesh 0.01 higher everywhere
    friction = _profile(xs, 0.5 + 2.0 * xs - 0.004)  # friction 0.1 -> 0.3 lowers S by 0.004
    exp_x = np.array([0.5e-3, 5e-3, 12e-3, 20e-3, 30e-3, 40e-3])
    exp = pb.ExperimentProfile(exp_x, 0.5 + 2.0 * exp_x + 0.05)
    table = load_experiment_uncertainty(MULLER / "experiment_uncertainty.yaml")
    budget = pb.profile_budget(
        base, exp, table.quantities["void_fraction"], table.x_axis_span,
        grid=pb.GridStudy(coarse, refinement_ratio=2.0),  # order: the solver's formal 1
        inputs=[pb.InputVariant("friction", friction, step=0.2, standard_uncertainty=0.087)],
        inputs_without_variant=["particle_diameter"])
    assert budget.x.tolist() == exp_x[1:].tolist()  # 0.5 mm lies outside the monitors
    assert budget.E == pytest.approx(np.full(5, -0.05), abs=1e-12)
    # GCI = 3 * 0.01 / (2 - 1); u_grid = GCI / 2
    assert budget.terms[vb.GRID] == pytest.approx(np.full(5, 0.015), rel=1e-9, abs=0)
    # |dS/dX| u_X = (0.004 / 0.2) * 0.087
    assert budget.terms["input:friction"] == pytest.approx(np.full(5, 0.02 * 0.087), rel=1e-9, abs=0)
    # a linear experimental profile: no box-average error
    assert budget.terms[vb.VOXEL] == pytest.approx(np.zeros(5), abs=1e-12)
    assert budget.terms[vb.SAMPLING] == pytest.approx(np.full(5, 0.01 / 2.2621571627982053), rel=1e-9, abs=0)
    assert budget.missing == ("input:particle_diameter",)


def test_baseline_budget_reproduces_the_committed_agreement_figures() -> None:
    results = json.loads(BASELINE.read_text())
    inputs = load_input_uncertainty(MULLER / "input_uncertainty.yaml")
    experiment = load_experiment_uncertainty(MULLER / "experiment_uncertainty.yaml")
    budgets = pb.base_run_budgets(results, inputs, experiment)
    blocks = {(r["run_id"], q["name"]): q["experiment"] for r in results["runs"] for q in r["quantities"]
              if q.get("experiment") and q["experiment"].get("rms_difference") is not None}
    assert len(budgets) == len(blocks) == 7
    for label, budget in budgets:
        block = blocks[(label["run"], label["quantity"])]
        summary = vb.profile_summary(budget)
        # E = S - D at the same points as the agreement figures
        assert summary.n_points == block["n_points"]
        assert summary.rms_E == pytest.approx(block["rms_difference"], rel=1e-9, abs=0)
        assert summary.mean_E == pytest.approx(block["mean_bias"], rel=1e-9, abs=0)
        assert set(budget.terms) == {vb.SAMPLING, vb.VOXEL, vb.DIGITISATION}
        assert budget.missing == (vb.GRID, "input:friction", "input:restitution", "input:particle_diameter")
        assert np.all(budget.u_val >= budget.terms[vb.SAMPLING])
        # the sampling term lies between the monitor points' standard errors ci95 / t(0.975, 9)
        q = next(q for r in results["runs"] if r["run_id"] == label["run"] for q in r["quantities"]
                 if q["name"] == label["quantity"])
        se = np.array(q["ci95"]) / 2.2621571627982053
        assert np.all((budget.terms[vb.SAMPLING] >= se.min() - 1e-15) & (budget.terms[vb.SAMPLING] <= se.max() + 1e-15))


def test_baseline_budget_reads_the_data_files_like_the_harness() -> None:
    root = agreement.data_dir()
    if root is None or not (root / "muller").is_dir():
        pytest.skip("no Müller data directory ($HARNESS_DATA_DIR or ../shared/validation-data)")
    results = json.loads(BASELINE.read_text())
    inputs = load_input_uncertainty(MULLER / "input_uncertainty.yaml")
    experiment = load_experiment_uncertainty(MULLER / "experiment_uncertainty.yaml")
    from_blocks = pb.base_run_budgets(results, inputs, experiment)
    from_files = pb.base_run_budgets(results, inputs, experiment, pb.data_file_reader(root))
    assert [lab for lab, _ in from_files] == [lab for lab, _ in from_blocks]
    for (_, a), (_, b) in zip(from_blocks, from_files):
        assert a.E == pytest.approx(b.E, rel=1e-12, abs=1e-15)
        assert a.u_val == pytest.approx(b.u_val, rel=1e-12, abs=1e-15)


def test_committed_uncertainty_tables_load_and_state_their_reasons() -> None:
    inputs = load_input_uncertainty(MULLER / "input_uncertainty.yaml")
    assert [i.name for i in inputs.inputs] == ["friction", "restitution", "particle_diameter"]
    assert inputs.by_name("friction").study_step == pytest.approx(0.2)
    assert inputs.by_name("restitution").study_step == pytest.approx(-0.1)
    assert inputs.by_name("particle_diameter").study_step is None
    assert all(i.basis == "judgement" for i in inputs.inputs)
    experiment = load_experiment_uncertainty(MULLER / "experiment_uncertainty.yaml")
    assert experiment.quantities["void_fraction"].voxel_width == pytest.approx(1.9e-3)
    assert experiment.quantities["particle_vertical_velocity"].voxel_width == pytest.approx(0.94e-3)


def test_a_bad_uncertainty_file_is_refused_with_one_line(tmp_path: Path) -> None:
    text = (MULLER / "input_uncertainty.yaml").read_text().replace("standard_uncertainty: 0.043", "standard_uncertainty: -0.043")
    bad = tmp_path / "input_uncertainty.yaml"
    bad.write_text(text)
    with pytest.raises(UncertaintyFileError) as err:
        load_input_uncertainty(bad)
    message = str(err.value)
    assert "\n" not in message and str(bad) in message and "inputs.1.standard_uncertainty" in message
