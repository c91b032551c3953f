"""The performance chapter's cost-model table: predicted (run.json estimated_wall_s,
scaled by the load factor) vs measured wall time, runs outside 25 % marked."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from fixtures.synthetic_campaign import write_campaign
from harness.postprocess import ensure_results
from report.build import build_report
from report.campaign import load_campaign
from report.tables import prediction_rows
from fixtures.report_html import without_nobr

# builds a whole report (HTML only) from a synthetic campaign
pytestmark = pytest.mark.integration


def _priced_campaign(root: Path) -> Path:
    """Synthetic campaign whose run.json carry a prediction: the campaign's machine
    calibration is 2.0 s and the cost calibration's 1.0 s (load factor 2), every run
    predicted exactly except the first (predicted 1.5x too short) and the second
    (1.2x too long: inside 25 %)."""
    campaign = write_campaign(root / "smoke")
    state = json.loads((campaign / "campaign.json").read_text())
    walls = {(r["case"], r["run_id"]): r["wall_time_s"] for r in state["runs"]}
    for i, ((case, run_id), wall) in enumerate(walls.items()):
        path = campaign / case / run_id / "run.json"
        manifest = json.loads(path.read_text())
        skew = {0: 1 / 1.5, 1: 1.2}.get(i, 1.0)
        manifest["estimated_wall_s"] = wall / 2.0 * skew
        manifest["cost_model"] = {"calibration": "/x/cost-calibration-vm.json", "host": "vm",
                                  "date": "2026-12-16T18:00:00+00:00", "machine_calibration_s": 1.0,
                                  "bed_state": f"nightly/{case}/{run_id}" if i == 0 else None,
                                  "text": "cost model: calibration /x/cost-calibration-vm.json (host vm, 2026-12-16)"}
        path.write_text(json.dumps(manifest))
    ensure_results(campaign)
    return campaign


def test_prediction_rows_scale_by_the_load_and_flag_outside_25_percent(tmp_path: Path) -> None:
    rows = prediction_rows(load_campaign(_priced_campaign(tmp_path)))
    assert len(rows) == 15
    assert all(r["load_factor"] == pytest.approx(2.0) for r in rows)
    assert rows[0]["ratio"] == pytest.approx(1.5) and rows[0]["within"] is False
    assert rows[1]["ratio"] == pytest.approx(1 / 1.2) and rows[1]["within"] is True
    assert all(r["ratio"] == pytest.approx(1.0) and r["within"] for r in rows[2:])


@pytest.mark.timeout(1800)  # a whole report build; slow on a loaded machine
def test_performance_chapter_shows_predicted_vs_measured(tmp_path: Path) -> None:
    campaign = _priced_campaign(tmp_path)
    html = build_report(campaign, tmp_path / "out", pdf=False).html.read_text()
    section = without_nobr(html).split('<section id="performance">')[1].split("</section>")[0]
    assert "Cost model: predicted vs measured wall time" in section
    skewed = json.loads((campaign / "campaign.json").read_text())["runs"][0]  # predicted 1.5x too short
    case, run_id = skewed["case"], skewed["run_id"]
    row = re.search(rf"<tr[^>]*>\s*<td>{case}</td>\s*<td>{re.escape(run_id)}</td>(.*?)</tr>",
                    section.split("Cost model:")[1], re.S)
    assert row is not None, section[-3000:]
    assert "1.50" in row.group(1) and "OUTSIDE" in row.group(1)
    assert f"nightly/{case}/{run_id}" in row.group(1)  # the bed state that priced it
    assert section.count("packing estimate") >= 14
    assert "1 run(s) outside 25%" in section and f"{case}/{run_id}" in section
    assert "calibration /x/cost-calibration-vm.json (host vm, 2026-12-16)" in section


def test_runs_without_a_prediction_say_so(tmp_path: Path) -> None:
    campaign = write_campaign(tmp_path / "smoke")
    ensure_results(campaign)
    from report.tables import prediction_table

    table = prediction_table(load_campaign(campaign))
    assert all(row[3] == "–" and row[-1] == "–" for row in table.rows)
    assert "record no cost model" in table.caption


def test_a_run_with_cpu_time_is_judged_on_its_cpu_seconds(tmp_path: Path) -> None:
    """The model predicts CPU seconds: a run whose wall time was stretched by load (1.5x
    off) but whose CPU seconds match the prediction is inside."""
    campaign = _priced_campaign(tmp_path)
    first = json.loads((campaign / "campaign.json").read_text())["runs"][0]
    folder = campaign / first["case"] / first["run_id"]
    predicted = json.loads((folder / "run.json").read_text())["estimated_wall_s"]
    (folder / "cpu_time.json").write_text(json.dumps({"cpu_s": predicted * 1.1}))
    rows = {(r["case"], r["run_id"]): r for r in prediction_rows(load_campaign(campaign))}
    row = rows[(first["case"], first["run_id"])]
    assert row["ratio"] == pytest.approx(1.5) and row["cpu_ratio"] == pytest.approx(1.1) and row["within"] is True
