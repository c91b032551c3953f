"""No line break inside a number, run id, commit or date (issue 24: page 1 of the PDF set
"0.\\n0416" in the evidence cell, the HTML "U0./6"): report/nobreak.py finds the tokens,
the LaTeX escaper boxes them, the HTML sets them nowrap; checked on the generated
report.tex and index.html of a synthetic campaign with synthetic evidence, and in
headless Chromium at 390 px."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from fixtures.synthetic_campaign import write_campaign
from fixtures.synthetic_evidence import write_evidence
from harness.postprocess import ensure_results
from report.browser import chromium, layout_at
from report.nobreak import pieces
from report.render import html_nobreak, tex_escape


def _whole(text: str) -> list[str]:
    return [p for p, whole in pieces(text) if whole]


def test_numbers_ids_dates_and_units_are_whole() -> None:
    assert _whole("validation tier, U0.6, U0.9: void fraction: RMS difference 0.0317–0.0885, 0–14 % of points") == [
        "U0.6", "U0.9", "0.0317", "0.0885", "0", "14 %"]
    assert _whole("particle vertical velocity: RMS difference 0.0416–0.0897 m/s") == ["0.0416", "0.0897 m/s"]
    assert _whole("commit 622cb89, 2026-12-16") == ["622cb89", "2026-12-16"]
    assert _whole("bias -0.027 and +0.015; 24,436 core-s; M75_U1.20") == ["-0.027", "+0.015", "24,436", "M75", "U1.20"]
    # no digit, or a hash / path part too long to keep on one line: left breakable
    assert _whole("cases/baselines/validation/ and --history") == []
    assert _whole("e6651191e6f0fb10a71cd86af1ef2dac1ed9ecb5") == []
    assert "".join(p for p, _ in pieces("a 0.5 s, U0.6/x_y16.4mm.csv")) == "a 0.5 s, U0.6/x_y16.4mm.csv"


def test_latex_boxes_them_and_breaks_elsewhere() -> None:
    tex = tex_escape("RMS difference 0.0416–0.0897 m/s (U0.6, commit 622cb89, 2026-12-16); cases/baselines/")
    assert r"\mbox{0.0416}--\mbox{0.0897 m/s}" in tex
    assert r"\mbox{U0.6}" in tex and r"\mbox{622cb89}" in tex and r"\mbox{2026-12-16}" in tex
    assert r"cases/\allowbreak{}baselines/\allowbreak{}" in tex  # paths still break at their separators
    assert r"\mbox{14 \%}" in tex_escape("0–14 % of points")


def test_html_sets_them_nowrap_and_escapes() -> None:
    html = str(html_nobreak("U0.6 <b> & 0.0416 m/s"))
    assert html == '<span class="nobr">U0.6</span> &lt;b&gt; &amp; <span class="nobr">0.0416 m/s</span>'


@pytest.fixture(scope="module")
def rendered(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """report.tex and index.html of a synthetic smoke campaign with the synthetic evidence
    (rendered, not compiled: the test reads what LaTeX would be given)."""
    from report.build import report_context
    from report.campaign import load_campaign
    from report.render import render_html, render_tex

    root = tmp_path_factory.mktemp("nobreak")
    campaign = write_campaign(root / "smoke")
    ensure_results(campaign)
    out = root / "out"
    out.mkdir()
    context = report_context(load_campaign(campaign), out, evidence_dir=write_evidence(root / "evidence"))
    render_html(context, out)
    render_tex(context, out)
    return out


def _summary_tex(tex: str) -> str:
    return tex.split(r"\section*{Summary}")[1].split(r"\tableofcontents")[0]


def test_generated_latex_has_no_break_inside_a_number(rendered: Path) -> None:
    tex = (rendered / "report.tex").read_text()
    assert not re.search(r"\d[.,:]\\allowbreak\{\}\d", tex), re.search(r".{40}\d[.,:]\\allowbreak\{\}\d.{20}", tex)
    summary = _summary_tex(tex)
    muller = next(line for line in summary.splitlines() if "muller" in line or "M\u00fcller" in line)
    assert r"\mbox{0.032}--\mbox{0.084}" in muller and r"\mbox{U0.6}" in muller and r"\mbox{2026-12-16}" in muller
    # every digit of the evidence table sits in a box
    table = summary.split(r"\midrule")[1].split(r"\bottomrule")[0]
    outside = re.sub(r"\\mbox\{[^{}]*(?:\{[^{}]*\}[^{}]*)*\}", "", table)
    assert not re.search(r"\d", outside), outside


def test_generated_html_has_every_number_of_page_one_nowrap(rendered: Path) -> None:
    html = (rendered / "index.html").read_text()
    summary = html.split('<section id="summary">')[1].split("<details")[0]
    table = summary.split('<table class="evidence-summary">')[1].split("</table>")[0]
    assert '<span class="nobr">U0.6</span>' in table and '<span class="nobr">0.032</span>' in table
    outside = re.sub(r'<span class="nobr">.*?</span>', "", table)
    outside = re.sub(r"<[^>]+>", "", outside)
    assert not re.search(r"\d", outside), outside
    assert ".nobr { white-space: nowrap;" in html


@pytest.mark.integration  # a real headless Chromium
@pytest.mark.skipif(chromium() is None, reason="chromium not installed (Debian package `chromium`; make setup)")
@pytest.mark.parametrize("width", [1280, 390])
def test_no_token_is_set_on_two_lines_in_a_browser(rendered: Path, width: int) -> None:
    layout = layout_at(rendered, width)
    assert int(layout["data-summary-nobr"]) > 10, layout
    assert layout["data-summary-broken-tokens"] == "", layout


def test_the_minus_sign_is_set_not_dropped() -> None:
    """U+2212 (bias = code − experiment) is not in pdflatex's utf8 inputenc: it must be mapped."""
    assert "S $-$ D" in tex_escape("E = S − D") and "?" not in tex_escape("code − experiment")
