"""The regression chapter's trends of the nightly history (report/history.py,
report/trends.py) on a synthetic history of 35 nights written by the nightly
pipeline's own writer: one flagged night, one night missing a quantity."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from collections.abc import Sequence
from datetime import date, timedelta
from pathlib import Path

import pytest

from harness.pipeline.driver import resolve, run_pipeline
from harness.pipeline.history import Headline, NightEntry, RunEntry, append_entry
from report.build import build_report
from report.history import read_history
from fixtures.report_html import without_nobr

N_NIGHTS = 35
FLAGGED = 31  # index of the flagged night (inside the last 30)
MISSING = 33  # index of the night whose U0.9 run did not record its void fraction
START = date(2026, 11, 1)


def _date(i: int) -> str:
    return (START + timedelta(days=i)).isoformat()


def _headlines(i: int, run: str, missing: bool) -> list[Headline]:
    eps = 0.45 + 0.001 * i + (0.08 if i == FLAGGED else 0.0)
    out = [Headline(name="mean_temperature_end", quantity="particle_temperature", unit="K", reduction="scalar",
                    mean=330.0 + 0.01 * i, ci95=0.4)]
    if not missing:
        out.insert(0, Headline(name=f"voidfraction_y16.4_{run}", quantity="void_fraction", unit="-",
                               reduction="profile mean", mean=eps, ci95=0.02))
    return out


def _history(root: Path) -> Path:
    for i in range(N_NIGHTS):
        runs = [RunEntry(case="muller", run_id=run, state="finished", wall_time_s=120.0 + i,
                         calibrated_wall_time=60.0 + 0.5 * i + (40.0 if i == FLAGGED else 0.0) + (15.0 if run == "U0.9" else 0.0),
                         headlines=_headlines(i, run, i == MISSING and run == "U0.9"))
                for run in ("U0.6", "U0.9")]
        entry = NightEntry(date=_date(i), recorded_at=f"{_date(i)}T03:00:00+00:00", commit=f"c{i:04d}",
                           host="synthetic-host", tier="nightly", campaign=str(root / f"{_date(i)}-c{i:04d}"),
                           calibration_s=2.0, calibration={"seconds": 2.0},
                           verdict="fail" if i == FLAGGED else "pass", n_flagged=2 if i == FLAGGED else 0,
                           runs=runs)
        append_entry(root, entry)
    return root / "history.jsonl"


def _campaign(folder: Path) -> Path:
    """A post-processed nightly campaign (results.json only: the report reads nothing else it needs)."""
    folder.mkdir(parents=True)
    quantities = [{"name": "mean_temperature_end", "kind": "scalar", "quantity": "particle_temperature",
                   "unit": "K", "mean": 330.3, "ci95": 0.4}]
    runs = [{"case": "muller", "run_id": run, "state": "finished", "wall_time_s": 150.0, "quantities": quantities}
            for run in ("U0.6", "U0.9")]
    (folder / "results.json").write_text(json.dumps({"schema": 1, "campaign": folder.name, "tier": "nightly",
                                                     "runs": runs, "replicate_groups": [], "failures": []}))
    return folder


def _regression(html: str) -> str:
    return without_nobr(html).split('<section id="regression">')[1].split("</section>")[0]


@pytest.fixture
def nightly(tmp_path: Path) -> Path:
    root = tmp_path / "nightly"
    _history(root)
    return _campaign(root / f"{_date(N_NIGHTS - 1)}-c{N_NIGHTS - 1:04d}")


def test_reader_keeps_the_last_30_and_reports_bad_lines(tmp_path: Path) -> None:
    path = _history(tmp_path)
    with path.open("a") as out:
        out.write('{"date": "2026-12-31", "comm\n')  # cut off by a full disk
        out.write(json.dumps({"date": "2027-01-01", "runs": [{"case": "muller", "run_id": "U0.6"}]}) + "\n")
    history = read_history(path)
    assert history.n_total == N_NIGHTS + 1 and len(history.nights) == 30
    assert len(history.problems) == 1 and history.problems[0].startswith(f"history.jsonl:{N_NIGHTS + 1}: not JSON")
    sparse = history.nights[-1]  # a line with only a date and a bare run: everything else not recorded
    assert (sparse.commit, sparse.verdict, sparse.n_flagged, sparse.calibration_s) == (None, None, None, None)
    assert sparse.runs[0].calibrated_wall_time is None and sparse.runs[0].headlines == [] and not sparse.flagged
    assert [n.date for n in history.flagged] == [_date(FLAGGED)]
    missing = next(n for n in history.nights if n.date == _date(MISSING))
    u09 = next(r for r in missing.runs if r.run_id == "U0.9")
    assert [h.name for h in u09.headlines] == ["mean_temperature_end"]


def test_regression_chapter_shows_the_last_30_nights_with_the_flagged_one(nightly: Path, tmp_path: Path) -> None:
    result = build_report(nightly, tmp_path / "out", pdf=False)
    chapter = _regression(result.html.read_text())
    assert "History of the nightly regression" in chapter
    assert f"The last 30 of {N_NIGHTS} nights ({_date(5)} to {_date(N_NIGHTS - 1)}" in chapter
    for i in range(5):  # the five oldest nights are outside the window
        assert _date(i) not in chapter, _date(i)
    assert f"This campaign is the night of {_date(N_NIGHTS - 1)} (c{N_NIGHTS - 1:04d})." in chapter
    flagged = re.search(r'<strong class="flagged-nights">([^<]*)</strong>', chapter)
    assert flagged and flagged.group(1) == f"{_date(FLAGGED)} (c{FLAGGED:04d})"
    sources = re.findall(r'<img src="([^"]+)" alt="([^"]*)"', chapter)
    assert [Path(src).name for src, _ in sources] == ["trend_muller_headlines.png", "trend_calibrated_wall_time.png"]
    for src, caption in sources:
        png = tmp_path / "out" / src
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 5000, src
        assert f"flagged nights (red crosses): {_date(FLAGGED)} (c{FLAGGED:04d})" in caption
    headline_caption = sources[0][1]
    assert f"voidfraction_y16.4_U0.9 not recorded: U0.9 on {_date(MISSING)} (c{MISSING:04d})" in headline_caption
    assert "voidfraction_y16.4_U0.6 not recorded" not in headline_caption
    # the window's nights table: 30 rows, the flagged one marked
    rows = re.findall(r'<tr( class="[a-z]+")?><td>(\d{4}-\d\d-\d\d)</td>', chapter)
    assert [d for _, d in rows] == [_date(i) for i in range(5, N_NIGHTS)]
    assert [d for cls, d in rows if cls == ' class="fail"'] == [_date(FLAGGED)]


def test_explicit_history_file_and_campaign_without_history(tmp_path: Path) -> None:
    history = _history(tmp_path / "elsewhere")
    campaign = _campaign(tmp_path / "campaigns" / "smoke")
    html = build_report(campaign, tmp_path / "plain", pdf=False).html.read_text()
    chapter = _regression(html)
    assert "No history: this campaign is not a nightly one: there is no history.jsonl beside it" in chapter
    assert "<img" not in chapter and not (tmp_path / "plain" / "figures" / "trend_calibrated_wall_time.png").exists()
    proc = subprocess.run([sys.executable, "-m", "harness", "report", "--campaign", str(campaign), "--no-pdf",
                           "--out", str(tmp_path / "named"), "--history", str(history)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    chapter = _regression((tmp_path / "named" / "index.html").read_text())
    assert f"from <code>{history}</code>" in chapter and _date(FLAGGED) in chapter
    assert "This campaign is not among these nights" in chapter
    proc = subprocess.run([sys.executable, "-m", "harness", "report", "--campaign", str(campaign), "--no-pdf",
                           "--out", str(tmp_path / "bad"), "--history", str(tmp_path / "absent.jsonl")],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2 and "absent.jsonl does not exist" in proc.stderr


def test_history_without_a_readable_night_says_so(tmp_path: Path) -> None:
    campaign = _campaign(tmp_path / "nightly" / "2026-12-01-abc")
    (tmp_path / "nightly" / "history.jsonl").write_text('{"commit": "abc"}\n[1, 2]\n')
    chapter = _regression(build_report(campaign, tmp_path / "out", pdf=False).html.read_text())
    assert f"No history: {tmp_path / 'nightly' / 'history.jsonl'} holds no readable night." in chapter
    assert "history.jsonl:1: no date (YYYY-MM-DD); line left out" in chapter
    assert "history.jsonl:2: not a JSON object; line left out" in chapter


@pytest.mark.integration  # compiles the PDF: LaTeX, pdftotext
@pytest.mark.timeout(900)
def test_pdf_has_the_history_chapter_or_says_there_is_none(nightly: Path, tmp_path: Path) -> None:
    assert shutil.which("pdflatex"), "pdflatex missing: make setup installs texlive-latex-recommended"
    result = build_report(nightly, tmp_path / "out", pdf=True)
    assert result.pdf is not None, result.messages
    text = subprocess.run(["pdftotext", str(result.pdf), "-"], capture_output=True, text=True, check=True,
                          timeout=120).stdout
    words = " ".join(text.split())
    assert "History of the nightly regression" in words
    assert f"Flagged nights: {_date(FLAGGED)} (c{FLAGGED:04d})" in words
    assert f"The last 30 of {N_NIGHTS} nights" in words
    assert _date(0) not in words
    plain = build_report(_campaign(tmp_path / "campaigns" / "smoke"), tmp_path / "plain", pdf=True)
    assert plain.pdf is not None, plain.messages
    words = " ".join(subprocess.run(["pdftotext", str(plain.pdf), "-"], capture_output=True, text=True,
                                    check=True, timeout=120).stdout.split())
    assert "No history: this campaign is not a nightly one" in words and "the option --history FILE" in words


def test_nightly_pipeline_appends_the_night_before_its_report(tmp_path: Path) -> None:
    """The pipeline driver (harness pipeline nightly) with a runner that logs each
    stage's command: the night is post-processed and appended to the history before
    `harness report`, so its own report's trends end with it."""
    calls: list[list[str]] = []

    def logged(argv: Sequence[str]) -> int:
        calls.append(list(argv))
        if list(argv)[1:3] == ["-m", "postproc"]:  # what the post-processing writes: a whole, fresh campaign
            from test_pipeline_driver import fresh_results

            Path(argv[3]).mkdir(parents=True, exist_ok=True)
            (Path(argv[3]) / "results.json").write_text(json.dumps(fresh_results()))
        return 0

    baseline = tmp_path / "baseline.json"
    baseline.write_text("{}")
    pipeline = resolve("nightly", "local", "print", root=tmp_path / "nightly", baseline=baseline, verify=False)
    assert pipeline.campaign.parent == tmp_path / "nightly"
    assert run_pipeline(pipeline, run=logged) == 0
    order = [c[2:4] if c[2] == "harness" else c[2:3] for c in calls]
    assert order == [["harness", "run"], ["postproc"], ["harness", "compare"],
                     ["harness.pipeline.history"], ["harness", "calibrate"], ["harness", "report"]], calls
    assert calls[3][3:] == [str(pipeline.campaign), "--verdict-status", "0", "--runs", "pass",
                            "--verification", "not run", "--results", "pass"]
