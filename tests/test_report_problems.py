"""The report shows every run's recorded problems (results.json "problems"): a per-case
count with a link in the summary, and the list at the top of the case chapter, in the
HTML and in the PDF."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from harness.postprocess import ensure_results
from report.build import build_report
from fixtures.synthetic_campaign import write_campaign
from fixtures.report_html import without_nobr

# builds whole reports from synthetic campaigns: integration, not part of `make test-fast`
pytestmark = pytest.mark.integration

MISSING = "monitors/voidfraction_y16.5.csv"


def _section(html: str, section_id: str) -> str:
    return without_nobr(html).split(f'<section id="{section_id}"')[1].split("</section>")[0]


def _squeezed(text: str) -> str:
    """PDF text without line breaks, hyphenation at breaks and spaces (LaTeX breaks paths at / . _)."""
    return re.sub(r"\s+", "", text.replace("-\n", ""))


@pytest.fixture(scope="module")
def broken(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    root = tmp_path_factory.mktemp("problems")
    campaign = write_campaign(root / "smoke")
    (campaign / "muller" / "U0.6" / MISSING).unlink()
    velocity = campaign / "link" / "B2" / "monitors" / "velocity_y15.csv"
    lines = velocity.read_text().splitlines()
    fields = lines[7].split(",")
    fields[1] = "abc"  # file line 8, column n_0
    lines[7] = ",".join(fields)
    velocity.write_text("\n".join(lines) + "\n")
    ensure_results(campaign)  # as `harness report` does: the report only reads files
    result = build_report(campaign, root / "out", pdf=True)
    assert result.pdf is not None, result.messages
    return campaign, root / "out"


def test_summary_counts_problems_per_case_with_a_link(broken: tuple[Path, Path]) -> None:
    _, out = broken
    html = (out / "index.html").read_text()
    summary = without_nobr(_section(html, "summary"))
    block = summary.split('<div class="recorded-problems" id="summary-problems">')[1].split("</table>")[0]
    rows = re.findall(r"<tr class=\"warn\"><td>([a-z_]+)</td><td>(\d+)</td><td class=\"status\">(\d+)</td>"
                      r"<td><a href=\"#([^\"]+)\">", block)
    assert rows == [("muller", "1", "1", "case-muller-problems"), ("link", "1", "1", "case-link-problems")]
    # the links lead to the chapters' problem lists
    for _, _, _, anchor in rows:
        assert f'id="{anchor}"' in html


def test_chapter_starts_with_its_problems(broken: tuple[Path, Path]) -> None:
    _, out = broken
    html = (out / "index.html").read_text()
    muller = _section(html, "case-muller")
    top = muller.split('<h3 id="case-muller-evidence">')[0]
    assert 'id="case-muller-problems"' in top
    assert "<strong>U0.6</strong>" in top and MISSING in top and "monitor file missing" in top
    link = _section(html, "case-link").split('<h3 id="case-link-evidence">')[0]
    assert "<strong>B2</strong>" in link and "monitors/velocity_y15.csv line 8" in link
    assert "&#39;abc&#39; in column n_0 is not a number" in link
    # a chapter without problems has no such block
    assert "Recorded problems" not in _section(html, "case-patil")


def test_pdf_names_the_missing_monitor(broken: tuple[Path, Path]) -> None:
    _, out = broken
    if not shutil.which("pdftotext"):
        pytest.fail("pdftotext (poppler-utils) not installed")
    text = subprocess.run(["pdftotext", "-layout", str(out / "report.pdf"), "-"], capture_output=True,
                          text=True, check=True, timeout=120).stdout
    flat = _squeezed(text)
    assert flat.count("Recordedproblems") >= 3  # summary block and the two chapters
    assert _squeezed(f"U0.6: voidfraction_y16.5: {MISSING}: monitor file missing") in flat
    assert _squeezed("monitors/velocity_y15.csv line 8") in flat
    # the summary row links to the chapter by its section number
    summary = text.split("Recorded problems")[1]
    assert re.search(r"muller\s+1\s+1\s+Section\s+\d+", summary), summary[:800]


def test_clean_campaign_says_no_problem(tmp_path: Path) -> None:
    campaign = write_campaign(tmp_path / "smoke")
    ensure_results(campaign)  # as `harness report` does: the report only reads files
    html = build_report(campaign, tmp_path / "out", pdf=False).html.read_text()
    assert "No run recorded a problem" in _section(html, "summary")
    assert "recorded-problems" not in html.split("<style>")[0] + html.split("</style>")[1]
