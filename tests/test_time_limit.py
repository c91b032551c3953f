"""`harness submit --time auto`: the limit from the cost model (pure functions)."""

from __future__ import annotations

import pytest

from contracts.run_manifest import RunManifest
from harness.cost.model import FALLBACK, Work, predicted_wall_s
from harness.execution.time_limit import FLOOR_S, SAFETY_FACTOR, format_time_limit, manifest_estimate_s, time_limit_s


def test_limit_is_the_estimate_times_the_safety_factor_above_the_floor() -> None:
    assert time_limit_s(10 * 3600) == pytest.approx(SAFETY_FACTOR * 10 * 3600)
    assert time_limit_s(60.0) == FLOOR_S
    assert time_limit_s(10 * 3600, safety=2.0, floor_s=0) == 20 * 3600
    assert SAFETY_FACTOR > 2.2  # the measured under-prediction of a developed bed (README "Cost model")
    with pytest.raises(ValueError, match="at least 1"):
        time_limit_s(3600, safety=0.9)


def test_format_rounds_up_to_the_minute_and_counts_days() -> None:
    assert format_time_limit(3600.0) == "01:00:00"
    assert format_time_limit(3601.0) == "01:01:00"
    assert format_time_limit(1.5 * 24 * 3600 + 30) == "1-12:01:00"


def _run(**fields: float) -> RunManifest:
    return RunManifest.model_validate({"case": "muller", "run_id": "U0.9", **fields})


def test_estimate_from_run_json_steps_else_recorded_figures() -> None:
    manifest = RunManifest.model_validate({
        "case": "goldschmidt", "run_id": "X", "np": 8, "solver": "cfdDemFoam", "n_particles": 97000,
        "n_cells": 50000, "estimated_steps": {"dem": 4.0e7, "gas": 4.0e5}})
    work = Work("cfdDemFoam", 8, 97000, 50000, 4.0e7, 4.0e5)
    assert manifest_estimate_s(manifest, FALLBACK) == pytest.approx(predicted_wall_s(FALLBACK, work))
    assert manifest_estimate_s(_run(np=2, estimated_cost_s=100.0), FALLBACK) == 50.0
    assert manifest_estimate_s(_run(np=2, estimated_wall_s=70.0, estimated_cost_s=100.0), FALLBACK) == 70.0
    with pytest.raises(ValueError, match="no cost estimate"):
        manifest_estimate_s(RunManifest(case="muller", run_id="U0.9"), FALLBACK)
