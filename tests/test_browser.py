"""The HTML report in headless Chromium (Debian `chromium`): every image loads, the
chapters and the table of contents exist; a screenshot is kept as an artifact."""

from __future__ import annotations

import re
from html.parser import HTMLParser
from pathlib import Path

import pytest

from report.browser import chromium, dump_dom, layout_at, screenshot, serve
from harness.postprocess import ensure_results
from report.build import build_report
from fixtures.synthetic_campaign import write_campaign

pytestmark = [
    pytest.mark.integration,  # a real headless Chromium
    pytest.mark.skipif(chromium() is None, reason="chromium not installed (Debian package `chromium`; make setup)"),
]


class _Dom(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.images: list[dict[str, str | None]] = []
        self.ids: set[str] = set()
        self.toc_links: list[str] = []
        self.body: dict[str, str | None] = {}
        self._in_toc = False

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        if a.get("id"):
            self.ids.add(str(a["id"]))
        if tag == "img":
            self.images.append(a)
        elif tag == "body":
            self.body = a
        elif tag == "nav" and a.get("class") == "toc":
            self._in_toc = True
        elif tag == "a" and self._in_toc and str(a.get("href", "")).startswith("#"):
            self.toc_links.append(str(a["href"])[1:])

    def handle_endtag(self, tag: str) -> None:
        if tag == "nav":
            self._in_toc = False


@pytest.fixture(scope="module")
def report_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("browser")
    campaign = write_campaign(root / "smoke")
    ensure_results(campaign)  # as `harness report` does: the report only reads files
    return build_report(campaign, root / "out", pdf=False).html.parent


def test_page_loads_with_every_image(report_dir: Path, artifacts_dir: Path) -> None:
    with serve(report_dir) as url:
        dom = dump_dom(url + "index.html")
        shot = screenshot(url + "index.html", artifacts_dir / "report_smoke.png", 1280, 2000)
    parsed = _Dom()
    parsed.feed(dom)
    assert parsed.body.get("data-images-settled") == "yes", "the page's image check did not finish"
    assert len(parsed.images) >= 5
    for img in parsed.images:
        loaded = img.get("data-loaded")
        assert loaded is not None and loaded != "error" and int(loaded) > 0, f"image did not load: {img.get('src')}"
    for case in ("muller", "link", "goldschmidt", "patil", "li_janssen"):
        assert f"case-{case}" in parsed.ids
    for section in ("summary", "regression", "verification", "performance", "provenance"):
        assert section in parsed.ids
    assert parsed.toc_links and all(link in parsed.ids for link in parsed.toc_links)
    assert shot.stat().st_size > 50_000  # a rendered page, not a blank one


@pytest.mark.parametrize("width", [1280, 390])
def test_summary_has_no_horizontal_scroll(report_dir: Path, width: int) -> None:
    layout = layout_at(report_dir, width)
    assert int(layout["data-viewport-width"]) == width, layout
    assert int(layout["data-page-scroll-width"]) <= width, layout  # the page does not scroll sideways
    assert int(layout["data-summary-overflow"]) == 0, layout  # nor does anything inside the summary
    if width == 1280:
        assert int(layout["data-summary-bottom"]) <= 800, layout  # page 1 is one screen


def test_horizontal_scroll_is_detected(report_dir: Path, tmp_path: Path) -> None:
    # The check must be able to fail: a wide block in the summary.
    wide = tmp_path / "wide"
    wide.mkdir()
    html = (report_dir / "index.html").read_text()
    (wide / "index.html").write_text(html.replace('<section id="summary"><h2>Summary</h2>',
                                                  '<section id="summary"><h2>Summary</h2><div class="table-wrap">'
                                                  '<pre>' + "x" * 400 + '</pre></div>', 1))
    (wide / "figures").symlink_to(report_dir / "figures")
    assert int(layout_at(wide, 390)["data-summary-overflow"]) > 0


def test_broken_image_is_detected(report_dir: Path, tmp_path: Path) -> None:
    # The check must be able to fail: remove one figure and load the page again.
    broken = tmp_path / "broken"
    broken.mkdir()
    html = (report_dir / "index.html").read_text()
    (broken / "index.html").write_text(html)
    (broken / "figures").symlink_to(report_dir / "figures")
    first = re.search(r'<img src="([^"]+)"', html)
    assert first
    (broken / "index.html").write_text(html.replace(first.group(1), "figures/missing.png", 1))
    with serve(broken) as url:
        parsed = _Dom()
        parsed.feed(dump_dom(url + "index.html"))
    outcomes = [img.get("data-loaded") for img in parsed.images]
    assert outcomes.count("error") == 1
