"""Agreement with the experiment: only for comparable tiers, and with the experimental
interval (uncertainty column or lower/upper envelope) where the data file gives one.
Synthetic data files only (contracts/RESULTS.md describes the format)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Iterator

import numpy as np
import pytest

from postproc.campaign_results import campaign_results
from postproc.agreement import AGREEMENT_METRICS, agreement_metrics, read_experiment_csv
from fixtures.synthetic_campaign import write_campaign

REPO = Path(__file__).resolve().parents[1]
PIPELINE_TIERS = ("smoke", "nightly")


def test_uncertainty_column_gives_an_interval(tmp_path: Path) -> None:
    f = tmp_path / "u.csv"
    f.write_text("x_mm,void_fraction,uncertainty\n20,0.5,0.05\n10,0.4,-0.02\n")
    exp = read_experiment_csv(f)
    assert exp.interval == "uncertainty" and exp.x.tolist() == pytest.approx([0.01, 0.02])
    assert exp.lower.tolist() == pytest.approx([0.38, 0.45]) and exp.upper.tolist() == pytest.approx([0.42, 0.55])


def test_envelope_without_value_uses_its_mid_point(tmp_path: Path) -> None:
    f = tmp_path / "e.csv"
    f.write_text("t_s,temperature_lower,temperature_upper\n0,290,300\n1,292,296\n")
    exp = read_experiment_csv(f)
    assert exp.interval == "envelope" and exp.value.tolist() == [295.0, 294.0]
    assert exp.lower.tolist() == [290.0, 292.0] and exp.upper.tolist() == [300.0, 296.0]


@pytest.mark.parametrize("text,word", [
    ("x_m,v,uncertainty,lower,upper\n0,1,0.1,0.9,1.1\n", "not both"),
    ("x_m,v,lower\n0,1,0.9\n", "both a lower and an upper"),
    ("x_m,lower,upper\n0,1.2,0.9\n", "lower envelope above"),
    ("x_m,v,uncertainty\n0,1,abc\n", "not a number"),
])
def test_bad_interval_files_are_named_errors(tmp_path: Path, text: str, word: str) -> None:
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(ValueError, match=word):
        read_experiment_csv(f)


def test_a_point_agrees_when_the_intervals_overlap() -> None:
    # simulation 1.0 +- 0.1 everywhere; experiment 1.25, 1.05, 0.5
    sim = ([0.0, 1.0], [1.0, 1.0], [0.1, 0.1])
    x, value = [0.2, 0.5, 0.8], [1.25, 1.05, 0.5]
    bare = agreement_metrics(*sim, x, value)
    assert bare["fraction_inside_ci"] == pytest.approx(1 / 3)  # only 1.05 is inside the CI
    # experimental +-0.2 intervals: [1.05, 1.45] touches the CI [0.9, 1.1]; [0.3, 0.7] does not
    with_u = agreement_metrics(*sim, x, value, np.subtract(value, 0.2), np.add(value, 0.2))
    assert with_u["fraction_inside_ci"] == pytest.approx(2 / 3)
    # RMS and bias stay against the experimental value
    assert with_u["rms_difference"] == pytest.approx(bare["rms_difference"])
    assert with_u["mean_bias"] == pytest.approx((-0.25 - 0.05 + 0.5) / 3)


def test_curve_without_ci_against_an_envelope() -> None:
    m = agreement_metrics([0.0, 2.0], [300.0, 290.0], None, [0.0, 1.0, 2.0], [301.0, 290.0, 290.0],
                          [299.0, 286.0, 291.0], [303.0, 294.0, 292.0])
    # simulated 300, 295, 290: inside [299, 303], not inside [286, 294], not inside [291, 292]
    assert m["fraction_inside_ci"] == pytest.approx(1 / 3)
    assert agreement_metrics([0.0, 2.0], [300.0, 290.0], None, [1.0], [295.0])["fraction_inside_ci"] is None


def _quantities(results: dict[str, Any]) -> Iterator[dict[str, Any]]:
    for run in results.get("runs", []):
        yield from run.get("quantities", [])
    for group in results.get("replicate_groups", []):
        yield from group.get("quantities", [])


def _metrics_in(results: dict[str, Any]) -> list[str]:
    return [f"{q.get('name')}: {key}" for q in _quantities(results)
            for key in AGREEMENT_METRICS if key in (q.get("experiment") or {})]


@pytest.fixture
def data(tmp_path: Path) -> Path:
    """Synthetic data for every synthetic quantity that can have some: Muller profiles with an
    uncertainty, a Patil cooling curve as an envelope, a Goldschmidt segregation curve."""
    root = tmp_path / "data"
    (root / "muller").mkdir(parents=True)
    for u in ("0.6", "0.9"):
        (root / "muller" / f"U{u}_voidfraction_y16.4mm.csv").write_text(
            "x_m,void_fraction,uncertainty\n0.01,0.5,0.05\n0.02,0.55,0.05\n0.03,0.5,0.05\n")
    (root / "patil").mkdir()
    (root / "patil" / "M75_U1.343_temperature.csv").write_text(
        "t_s,temperature_K_lower,temperature_K_upper\n0.01,340,380\n0.03,330,370\n")
    (root / "goldschmidt").mkdir()
    (root / "goldschmidt" / "X1_0.25_segregation_index.csv").write_text("t_s,s\n0.01,0.0\n0.03,0.1\n")
    return root


@pytest.mark.parametrize("tier", [*PIPELINE_TIERS, "validation", "release"])
def test_agreement_metrics_only_for_comparable_tiers(tmp_path: Path, data: Path, tier: str) -> None:
    campaign = write_campaign(tmp_path / tier, seeds=2, tier=tier)
    comparable = tier in ("validation", "release")
    for run_json in campaign.glob("*/*/run.json"):
        manifest = json.loads(run_json.read_text())
        run_json.write_text(json.dumps({**manifest, "comparable_with_experiment": comparable}))
    results = campaign_results(campaign, data_root=data, progress=False)
    with_data = [q for q in _quantities(results) if q.get("experiment")]
    assert len(with_data) >= 4  # the data files above are found in every tier
    assert {r["comparable_with_experiment"] for r in results["runs"]} == {comparable}
    if comparable:
        assert all(isinstance(q["experiment"]["rms_difference"], float) for q in with_data)
        patil = next(q for q in with_data if q["quantity"] == "particle_temperature")
        assert patil["experiment"]["interval"] == "envelope" and patil["experiment"]["fraction_inside_ci"] is not None
        muller = next(q for q in with_data if q["quantity"] == "void_fraction")
        assert muller["experiment"]["interval"] == "uncertainty"
        assert muller["experiment"]["upper"] == pytest.approx([0.55, 0.6, 0.55])
    else:
        assert _metrics_in(results) == []
        assert {r["agreement"] for r in results["runs"]} == {"pipeline check: not comparable with the experiment"}


def test_run_json_without_the_flag_is_a_pipeline_check(tmp_path: Path, data: Path) -> None:
    campaign = write_campaign(tmp_path / "old", tier="release")  # synthetic run.json has no flag
    results = campaign_results(campaign, data_root=data, progress=False)
    assert _metrics_in(results) == [] and any(q.get("experiment") for q in _quantities(results))


@pytest.mark.parametrize("tier", PIPELINE_TIERS)
def test_committed_pipeline_baselines_carry_no_agreement_metric(tier: str) -> None:
    path = REPO / "cases" / "baselines" / tier / "results.json"
    if not path.is_file():
        pytest.skip(f"no committed {tier} baseline")
    results = json.loads(path.read_text())
    assert results["tier"] == tier
    assert _metrics_in(results) == []
