"""`harness report` on synthetic campaigns (run folders per contracts/RUN_FOLDER.md,
post-processed by the real postproc): HTML and PDF, chapters, figures, experiment."""

from __future__ import annotations

import csv
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from harness.postprocess import ensure_results
from report.build import build_report
from report.campaign import CampaignError
from fixtures.synthetic_campaign import write_campaign
from fixtures.report_html import without_nobr

# builds whole reports from synthetic campaigns: integration, not part of `make test-fast`
pytestmark = pytest.mark.integration

CASES = ("muller", "link", "goldschmidt", "patil", "li_janssen")


def _harness(*args: str, data: Path | None = None) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "HARNESS_DATA_DIR": str(data)} if data is not None else None
    return subprocess.run([sys.executable, "-m", "harness", *args], capture_output=True, text=True, timeout=600, env=env)


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory,
          fixture_data_dir: Path) -> tuple[Path, Path, subprocess.CompletedProcess[str]]:
    """`harness report` on a synthetic smoke campaign, with the data directory `harness
    data fetch` writes from the fixture upstream (conftest.py), on any clone."""
    root = tmp_path_factory.mktemp("rep")
    campaign = write_campaign(root / "smoke")
    assert not (campaign / "results.json").exists()  # `harness report` must run the post-processing
    proc = _harness("report", "--campaign", str(campaign), "--out", str(root / "out"), data=fixture_data_dir)
    return campaign, root / "out", proc


def _chapters(html: str) -> dict[str, str]:
    parts = re.split(r'<section id="(case-[a-z_]+)" class="chapter">', html)
    return {parts[i].removeprefix("case-"): parts[i + 1].split("</section>")[0] for i in range(1, len(parts), 2)}


@pytest.mark.integration  # `harness report` with the PDF: LaTeX, pdftoppm
@pytest.mark.timeout(900)
def test_report_writes_html_and_pdf(built: tuple[Path, Path, subprocess.CompletedProcess[str]]) -> None:
    campaign, out, proc = built
    assert proc.returncode == 0, proc.stderr
    assert (campaign / "results.json").is_file(), "postproc was not run"
    assert (out / "index.html").is_file()
    assert shutil.which("pdflatex"), "pdflatex missing: make setup installs texlive-latex-recommended"
    pdf = out / "report.pdf"
    assert pdf.is_file() and pdf.read_bytes()[:5] == b"%PDF-"
    assert str(out / "index.html") in proc.stdout


@pytest.mark.integration  # `harness report` with the PDF: LaTeX, pdftoppm
@pytest.mark.timeout(900)
def test_five_chapters_each_with_a_figure_that_exists(built: tuple[Path, Path, subprocess.CompletedProcess[str]]) -> None:
    _, out, _ = built
    chapters = _chapters((out / "index.html").read_text())
    assert list(chapters) == list(CASES)
    for case, body in chapters.items():
        sources = re.findall(r'<img src="([^"]+)"', body)
        assert sources, f"chapter {case} has no figure"
        for src in sources:
            assert not src.startswith(("http:", "https:", "/")), src  # relative, no external resources
            assert (out / src).is_file() and (out / src).stat().st_size > 5000, src
    assert "<link" not in (out / "index.html").read_text()  # CSS inline, nothing fetched


@pytest.mark.integration  # `harness report` with the PDF: LaTeX, pdftoppm
@pytest.mark.timeout(900)
def test_chapters_carry_spec_parameters_notes_and_metrics(built: tuple[Path, Path, subprocess.CompletedProcess[str]]) -> None:
    _, out, _ = built
    chapters = _chapters((out / "index.html").read_text())
    muller = chapters["muller"]
    # the spec's parameters, grouped, one click away (a collapsed section at the chapter's end)
    parameters = muller.split('<details id="case-muller-parameters">')[1]
    assert "<caption>particles</caption>" in parameters and "diameter" in parameters and "1.2 mm" in parameters
    assert "synthetic muller spec for tests" in muller  # the spec's notes
    assert '<details id="case-muller-metrics">' in muller
    # this campaign's part of the chapter, after the committed evidence
    campaign_part = muller.split('id="case-muller-campaign"')[1]
    # a smoke run is a pipeline check: no agreement metric, whatever data there is
    assert "pipeline check: not comparable with the experiment" in campaign_part and "RMS" not in campaign_part
    for case in ("link", "goldschmidt", "patil", "li_janssen"):
        assert "No experimental data for this case" in chapters[case], case


def test_report_reads_files_and_never_runs_the_post_processing(tmp_path: Path) -> None:
    campaign = write_campaign(tmp_path / "smoke")
    with pytest.raises(CampaignError, match="results.json does not exist"):
        build_report(campaign, tmp_path / "out", pdf=False)
    assert not (campaign / "results.json").exists()
    assert not (tmp_path / "out").exists()


def test_muller_figures_show_the_experimental_points(tmp_path: Path, fixture_data_dir: Path,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    """The report's comparison figures on the files `harness data fetch` writes (from the
    fixture upstream: conftest.py), so that it runs on any clone."""
    monkeypatch.setenv("HARNESS_DATA_DIR", str(fixture_data_dir))
    root = fixture_data_dir
    campaign = write_campaign(tmp_path / "smoke")
    ensure_results(campaign)  # as `harness report` does: the report only reads files
    result = build_report(campaign, tmp_path / "out", pdf=False)
    muller = next(ch for ch in result.chapters if ch.case == "muller")
    by_file = {Path(f.file).stem: f for f in muller.figures}
    void_u09 = by_file["muller_U0.9_void_fraction"]
    expected = [f"muller/U0.9_voidfraction_y{e}mm.csv" for e in ("16.4", "31.2")]
    assert sorted(Path(p).name for p in void_u09.experiment_files) == sorted(Path(p).name for p in expected)
    n_rows = sum(sum(1 for _ in csv.reader((root / f).open())) - 1 for f in expected)
    assert void_u09.n_experiment_points == n_rows
    assert by_file["muller_U0.9_particle_vertical_velocity"].n_experiment_points > 0
    assert by_file["muller_U0.6_void_fraction"].n_experiment_points > 0
    # no velocity data at U = 0.6 m/s: that figure is the simulation alone and says so
    alone = by_file["muller_U0.6_particle_vertical_velocity"]
    assert alone.n_experiment_points == 0 and "simulation alone" in alone.caption


def test_missing_spec_verification_and_comparison_are_stated(tmp_path: Path) -> None:
    campaign = write_campaign(tmp_path / "smoke")
    shutil.rmtree(campaign / "_specs" / "patil")
    ensure_results(campaign)  # as `harness report` does: the report only reads files
    result = build_report(campaign, tmp_path / "out", pdf=False)
    html = result.html.read_text()
    patil = _chapters(html)["patil"]
    assert "Spec file not available" in patil and "is absent" in patil
    assert "Verification was not run" in html
    assert "No regression comparison" in html


def test_verification_and_comparison_appear(tmp_path: Path) -> None:
    campaign = write_campaign(tmp_path / "smoke")
    checks = [
        {"name": "binary_collision_restitution", "value": 0.951, "reference": 0.95, "tolerance": 0.0095, "unit": "-", "passed": True},
        {"name": "ergun_pressure_drop", "value": 1210.0, "reference": 1100.0, "tolerance": 55.0, "unit": "Pa/m", "passed": False},
    ]
    (campaign / "verification.json").write_text(json.dumps(checks))
    from postproc.campaign_results import campaign_results

    campaign_results(campaign)
    baseline = tmp_path / "baseline"
    baseline.mkdir()
    shutil.copy(campaign / "results.json", baseline / "results.json")
    assert _harness("compare", "--campaign", str(campaign), "--baseline", str(baseline)).returncode == 0
    ensure_results(campaign)  # as `harness report` does: the report only reads files
    html = build_report(campaign, tmp_path / "out", pdf=False).html.read_text()
    section = html.split('<section id="verification">')[1].split("</section>")[0]
    assert "binary_collision_restitution" in section and "ergun_pressure_drop" in section
    assert '<tr class="fail">' in section and '<tr class="pass">' in section
    assert "Regression verdict: PASS" in html


@pytest.mark.integration  # `harness report` with the PDF: LaTeX, pdftoppm
@pytest.mark.timeout(900)
def test_pdf_pages_render(built: tuple[Path, Path, subprocess.CompletedProcess[str]], artifacts_dir: Path) -> None:
    _, out, _ = built
    if not shutil.which("pdftoppm"):
        pytest.skip("pdftoppm (poppler-utils) not installed")
    prefix = artifacts_dir / "report_pdf_page"
    subprocess.run(["pdftoppm", "-png", "-r", "60", "-f", "1", "-l", "4", str(out / "report.pdf"), str(prefix)],
                   check=True, timeout=120)
    pages = sorted(artifacts_dir.glob("report_pdf_page-*.png"))
    assert len(pages) >= 4
    text = subprocess.run(["pdftotext", str(out / "report.pdf"), "-"], capture_output=True, text=True, check=True).stdout
    for title in ("Müller", "Link", "Goldschmidt", "Patil", "Li-Janssen", "Verification", "Performance", "Provenance"):
        assert title in text, title


def _summary(html: str) -> str:
    return without_nobr(html).split('<section id="summary">')[1].split("</section>")[0]


def _comparable_campaign(root: Path, tier: str) -> Path:
    campaign = write_campaign(root / tier, tier=tier)
    for run_json in campaign.glob("*/*/run.json"):
        manifest = json.loads(run_json.read_text())
        run_json.write_text(json.dumps({**manifest, "comparable_with_experiment": tier in ("validation", "release")}))
    return campaign


def _muller_data(root: Path) -> Path:
    data = root / "data"
    (data / "muller").mkdir(parents=True)
    for u in ("0.6", "0.9"):
        (data / "muller" / f"U{u}_voidfraction_y16.4mm.csv").write_text(
            "x_m,void_fraction,uncertainty\n0.01,0.5,0.02\n0.02,0.55,0.02\n0.03,0.5,0.02\n")
    return data


@pytest.mark.parametrize("tier", ["smoke", "validation"])
def test_summary_says_this_campaigns_standing_per_case(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, tier: str) -> None:
    monkeypatch.setenv("HARNESS_DATA_DIR", str(_muller_data(tmp_path)))
    campaign = _comparable_campaign(tmp_path, tier)
    ensure_results(campaign)  # as `harness report` does: the report only reads files
    summary = _summary(build_report(campaign, tmp_path / "out", pdf=False).html.read_text())
    compact = summary.split("<details")[0]
    rows = re.findall(r'<tr class="(?:evidence|never)">(.*?)</tr>', compact, re.S)
    assert len(rows) == 5  # one line per case
    this_campaign = [re.findall(r"<td>(.*?)</td>", without_nobr(r), re.S)[-1] for r in rows]
    if tier == "smoke":
        assert all(c == "smoke tier: pipeline check only" for c in this_campaign)
    else:
        muller = this_campaign[0]
        assert muller.count("RMS") == 2 and "inside the CI" in muller  # U0.6, U0.9 at 16.5 mm have data
        assert "pipeline check" not in " ".join(this_campaign)
    # every quantity of the campaign one click away
    rows_all = re.findall(r"<tr[^>]*>(.*?)</tr>", summary.split('<details id="every-quantity">')[1], re.S)
    assert len([r for r in rows_all if "<td" in r]) > 30
