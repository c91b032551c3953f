"""Page 1 of the report and the committed validation evidence (issue 24; Patil's blind
prediction and its cost, issue 20), built from a synthetic campaign and a synthetic
evidence folder (tests/fixtures/synthetic_evidence.py): what page 1 says, the page
count, the Patil chapter before and after experimental data, the cost per phase."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fixtures.synthetic_campaign import write_campaign
from fixtures.synthetic_evidence import MULLER_COMMIT, PATIL_COMMIT, write_evidence
from harness.postprocess import ensure_results
from report.evidence import NO_DATA, load_evidence
from report.figures import flat_within_ci
from report.tables import parameter_groups
from report.campaign import Spec
from fixtures.report_html import without_nobr

MAX_SMOKE_PAGES = 20


def _section(html: str, section_id: str) -> str:
    return without_nobr(html).split(f'<section id="{section_id}"')[1].split("</section>")[0]


def _text(fragment: str) -> str:
    import html as _html

    return " ".join(_html.unescape(re.sub(r"<[^>]+>", " ", without_nobr(fragment))).split())


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """A smoke-like campaign compared with a baseline in which one quantity moved, one
    failing verification check, and the synthetic evidence (Müller, Patil's prediction)."""
    from postproc.campaign_results import campaign_results
    from report.build import build_report

    root = tmp_path_factory.mktemp("summary")
    campaign = write_campaign(root / "smoke")
    campaign_results(campaign)
    baseline = root / "baseline"
    baseline.mkdir()
    results = json.loads((campaign / "results.json").read_text())
    moved = next(q for r in results["runs"] if r["case"] == "link" and r["run_id"] == "B2" for q in r["quantities"]
                 if q["name"].startswith("particle_vertical_velocity_y"))
    moved["mean"] = [m + 5.0 for m in moved["mean"]]  # far outside every CI: flagged
    (baseline / "results.json").write_text(json.dumps(results))
    proc = subprocess.run([sys.executable, "-m", "harness", "compare", "--campaign", str(campaign), "--baseline",
                           str(baseline)], capture_output=True, text=True, timeout=600)
    assert (campaign / "comparison.json").is_file(), proc.stderr
    checks = [{"name": f"check_{i}", "value": 1.0, "reference": 1.0, "tolerance": 0.1, "unit": "-", "passed": i != 7}
              for i in range(34)]
    (campaign / "verification.json").write_text(json.dumps(checks))
    ensure_results(campaign)
    evidence = write_evidence(root / "evidence")
    result = build_report(campaign, root / "out", pdf=True, evidence_dir=evidence)
    assert result.pdf is not None, result.messages
    return campaign, root / "out"


@pytest.mark.integration  # a whole report with its PDF: LaTeX, poppler
@pytest.mark.timeout(1800)
def test_page_one_html_answers_the_two_questions(built: tuple[Path, Path]) -> None:
    _, out = built
    html = (out / "index.html").read_text()
    summary = _section(html, "summary")
    top = _text(summary.split("<details")[0])
    rows = {_text(r.split("</td>")[0]): _text(r) for r in re.findall(r'<tr class="(?:evidence|never)">(.*?)</tr>', summary, re.S)}
    assert len(rows) == 5
    muller = next(v for k, v in rows.items() if k.startswith("Müller"))
    assert "validation tier, U0.6, U0.9" in muller and "void fraction: RMS difference 0.032–0.084" in muller
    assert "5–14 % of points inside the 95 % CI" in muller
    assert f"commit {MULLER_COMMIT}, 2026-12-16" in muller  # the latest date of the command file
    assert "smoke tier: pipeline check only" in muller
    for case in ("Link", "Goldschmidt", "Li-Janssen"):
        assert "never run as the experiment" in next(v for k, v in rows.items() if k.startswith(case)), case
    patil = next(v for k, v in rows.items() if k.startswith("Patil"))
    assert "blind prediction committed (M75_U1.20)" in patil and NO_DATA in patil and PATIL_COMMIT in patil
    assert "agree" not in patil
    # the regression as exceptions: counted, the one flagged quantity listed with its figure
    counted = re.search(r"Regression: FAIL, (\d+) of (\d+) quantities within tolerance", top)
    assert counted and int(counted.group(1)) == int(counted.group(2)) - 1, top
    flagged = re.findall(r'<tr class="fail">(.*?)</tr>', summary.split("<details")[0], re.S)
    assert len(flagged) == 1 and "B2" in flagged[0] and "particle_vertical_velocity_y" in flagged[0]
    assert re.search(r"Figure 2\.\d+", _text(flagged[0])), flagged[0]
    assert "Verification: 33 of 34 physics checks passed; failed: check_7" in top
    # every quantity is one click away, not on the page
    assert '<details id="every-quantity">' in summary
    assert "<td class=\"status\">pass</td>" not in summary.split("<details")[0]  # no row per passing quantity


@pytest.mark.integration
@pytest.mark.timeout(1800)
def test_page_one_pdf_and_page_count(built: tuple[Path, Path], artifacts_dir: Path) -> None:
    _, out = built
    pdf = out / "report.pdf"
    info = subprocess.run(["pdfinfo", str(pdf)], capture_output=True, text=True, check=True).stdout
    pages = int(re.search(r"Pages:\s+(\d+)", info).group(1))
    assert pages <= MAX_SMOKE_PAGES, pages
    page1 = " ".join(subprocess.run(["pdftotext", "-f", "1", "-l", "1", str(pdf), "-"], capture_output=True,
                                    text=True, check=True).stdout.split())
    for words in ("Does the model reproduce the experiments?", "Did this campaign change anything?",
                  "never run as the experiment", f"commit {MULLER_COMMIT}", "RMS difference 0.032–0.084",
                  "Regression: FAIL", "quantities within tolerance", "Verification: FAIL, 33 of 34"):
        assert words in page1, (words, page1)
    page2 = subprocess.run(["pdftotext", "-f", "2", "-l", "2", str(pdf), "-"], capture_output=True, text=True,
                           check=True).stdout
    assert page2.lstrip().startswith("Contents")  # the summary ended on page 1
    subprocess.run(["pdftoppm", "-png", "-r", "60", "-f", "1", "-l", "1", str(pdf), str(artifacts_dir / "summary_page")],
                   check=True, timeout=120)
    text = subprocess.run(["pdftotext", str(pdf), "-"], capture_output=True, text=True, check=True).stdout
    assert "The full regression table" in text and "metrics and spec parameters" in text  # the appendices


@pytest.mark.integration
@pytest.mark.timeout(1800)
def test_chapters_open_with_their_evidence(built: tuple[Path, Path]) -> None:
    _, out = built
    html = (out / "index.html").read_text()
    muller = _section(html, "case-muller")
    evidence = muller.split('id="case-muller-campaign"')[0]
    assert 'id="case-muller-evidence"' in evidence and "figures/evidence/muller_U0.6_void_fraction.png" in evidence
    assert (out / "figures" / "evidence" / "muller_U0.9_void_fraction.png").is_file()
    assert f"commit {MULLER_COMMIT}" in evidence and without_nobr(evidence).count("<tr><td>U0.") == 4
    campaign_part = muller.split('id="case-muller-campaign"')[1]
    assert "smoke tier, a pipeline check, not comparable with the experiment" in campaign_part
    assert "RMS" not in campaign_part.split("<details")[0]
    assert '<details id="case-muller-parameters">' in muller and "<caption>particles</caption>" in muller
    patil = _section(html, "case-patil")
    comparison = _text(patil.split('id="case-patil-comparison">')[1])
    assert comparison.startswith("Comparison with the experiment " + NO_DATA), comparison[:200]
    assert "prediction" in _text(patil.split('id="case-patil-comparison"')[0])
    assert "3010" in patil  # the energy balance
    link = _text(_section(html, "case-link").split('id="case-link-campaign"')[0])
    assert "Never run as the experiment" in link
    perf = _text(_section(html, "performance"))
    assert "Full validation run of patil: predicted vs measured cost per phase" in perf
    assert "prediction committed, run not finished" in perf and "24,436" in perf


def test_patil_comparison_appears_when_the_experiment_block_does(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    data = tmp_path / "data"
    monkeypatch.setenv("HARNESS_DATA_DIR", str(data))
    (data / "patil").mkdir(parents=True)
    before = load_evidence(["patil"], tmp_path / "out", write_evidence(tmp_path / "e1"))["patil"].prediction
    assert before is not None and not before.has_data and before.opening.startswith(NO_DATA)
    # the user adds the data file: until results.json is post-processed again the report says so
    (data / "patil" / "M75_U1.20_temperature.csv").write_text("t_s,temperature_K\n1,330\n")
    waiting = load_evidence(["patil"], tmp_path / "out", write_evidence(tmp_path / "e2"))["patil"].prediction
    assert waiting is not None and "patil/M75_U1.20_temperature.csv is in the data directory" in waiting.opening
    # post-processed with it: the experiment block is there, and so is the comparison
    ev = load_evidence(["patil"], tmp_path / "out", write_evidence(tmp_path / "e3", patil_experiment=True))["patil"]
    assert ev.prediction is not None and ev.prediction.has_data
    assert ev.prediction.comparison == ["M75_U1.20: RMS difference 1.23 K, 30 % of points inside the 95 % CI "
                                        "(10 points of patil/M75_U1.20_temperature.csv)"]
    assert ev.prediction.figures[0].caption.startswith("Prediction:") and "against the experimental points" in ev.prediction.figures[0].caption
    assert (tmp_path / "out" / ev.prediction.figures[0].file).is_file()


def test_without_patil_results_the_cost_prediction_alone(tmp_path: Path) -> None:
    ev = load_evidence(["patil", "link"], tmp_path / "out", write_evidence(tmp_path / "e", patil_results=False))
    assert ev["patil"].prediction is None
    assert ev["patil"].summary.startswith("never run as the experiment (full-bed cost prediction committed")
    assert ev["link"].summary == "never run as the experiment" and ev["link"].cost is None
    rows = ev["patil"].cost.table().rows
    assert rows[0][:4] == ["M75_U1.20", "2", "predicted", "24,436"] and rows[1][3] == "run not finished"


def test_measured_cost_is_set_against_the_prediction_per_phase(tmp_path: Path) -> None:
    cost = load_evidence(["patil"], tmp_path / "out", write_evidence(tmp_path / "e", cost_measured=True))["patil"].cost
    assert cost is not None and cost.measured_file.endswith("cost_measured.json")
    table = cost.table()
    measured, ratio = table.rows[1], table.rows[2]
    assert measured[2] == "measured (2 segments)" and measured[3:6] == ["26,000", "2,700", "900"]
    assert ratio[3] == f"{26000 / 24435.6:.2f}" and ratio[8] == f"{15000 / 13770.4:.2f}" and table.status[2] == "pass"
    assert table.rows[3][2] == "predicted" and table.rows[4][3] == "run not finished"  # the other runs


def test_the_committed_evidence_reads(tmp_path: Path) -> None:
    """The repository's own cases/baselines/validation/: Müller compared, Patil's cost predicted."""
    ev = load_evidence(["muller", "patil", "link"], tmp_path / "out")
    assert ev["muller"].compared and ev["muller"].provenance.commit == "622cb89"
    assert ev["muller"].provenance.date == "2026-12-16" and len(ev["muller"].figures) == 2
    assert "void fraction: RMS difference" in ev["muller"].summary
    assert ev["patil"].cost is not None and ev["patil"].cost.rows[0].predicted["dem"] == pytest.approx(24435.6)
    assert ev["patil"].cost.provenance.commit == "17f1312"  # the commit that holds the prediction (made at fabe2a4)
    # the finished M75_U1.20 run (issue 20): a prediction with its band, no data, a closed energy balance
    pred = ev["patil"].prediction
    assert pred is not None and not pred.has_data and [r["run_id"] for r in pred.runs] == ["M75_U1.20"]
    balance = pred.runs[0]["energy_balance"]
    assert abs(balance["residual_relative"]) < 1e-5 and balance["heat_given_by_particles"] > 0
    assert (tmp_path / "out" / pred.figures[0].file).is_file() and pred.figures[0].caption.startswith("Prediction:")
    measured = ev["patil"].cost.rows[0].measured
    assert measured is not None and measured["segments"] == 3 and measured["gas_steps"]["kept"] == 39155
    assert measured["core_s"] == pytest.approx(sum(measured["core_s_by_phase"].values()), abs=3)


def test_a_flat_profile_is_one_line() -> None:
    flat = {"mean": [0.80, 0.81, 0.82, 0.81], "ci95": [0.015, 0.015, 0.02, 0.015]}
    shaped = {"mean": [0.5, 0.6, 0.7, 0.6], "ci95": [0.02] * 4}
    assert flat_within_ci(flat) and not flat_within_ci(shaped)
    assert not flat_within_ci({"mean": [0.8, 0.8], "ci95": [None, 0.1]})  # no CI: not judged flat


def test_parameters_are_grouped() -> None:
    spec = Spec(Path("spec.yaml"), {"title": "t", "report_chapter": 3, "geometry": {"Lx": "44 mm"},
                                    "mesh": {"cells": [32, 128, 8]}, "gas": {"density": "1.2 kg/m3"},
                                    "particles": {"diameter": "1.2 mm"}, "contact": {"e": 0.9},
                                    "inlet": {"U": 0.6}, "monitors": [{"name": "m1", "type": "x"}],
                                    "tiers": {"smoke": {"end_time": 0.05}}, "solver": "cfdDemFoam"})
    groups = dict(parameter_groups(spec))
    assert list(groups) == ["geometry", "gas", "particles", "contact", "inlet", "monitors", "tiers", "other"]
    assert ["Lx", "44 mm"] in groups["geometry"].rows and ["mesh.cells", "32, 128, 8"] in groups["geometry"].rows
    assert ["smoke.end_time", "0.05"] in groups["tiers"].rows and ["solver", "cfdDemFoam"] in groups["other"].rows
