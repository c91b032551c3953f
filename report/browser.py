"""Open the HTML report in headless Chromium (Debian `chromium`) the way a reader would.

The report folder is served over http://127.0.0.1 (python's http.server, a fresh
port), Chromium loads the page with network features off and a throw-away
profile, and ``--dump-dom`` returns the DOM after the page's own inline script has
marked every <img> with ``data-loaded`` (its naturalWidth, or "error").
"""

from __future__ import annotations

import contextlib
import functools
import http.server
import shutil
import subprocess
import tempfile
import threading
from collections.abc import Iterator
from pathlib import Path

CHROMIUM_FLAGS = (
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--hide-scrollbars", "--mute-audio",
)
TIMEOUT_S = 120


def chromium() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser")


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args: object) -> None:  # noqa: A002 - stdlib signature
        pass


@contextlib.contextmanager
def serve(folder: Path) -> Iterator[str]:
    """Serve ``folder`` on 127.0.0.1 at a free port; yields the base URL."""
    handler = functools.partial(_QuietHandler, directory=str(folder))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}/"
    finally:
        server.shutdown()
        server.server_close()


def _run(args: list[str]) -> subprocess.CompletedProcess[str]:
    exe = chromium()
    if exe is None:
        raise FileNotFoundError("chromium is not installed (Debian package `chromium`)")
    with tempfile.TemporaryDirectory(prefix="report-chromium-") as profile:
        return subprocess.run(
            [exe, *CHROMIUM_FLAGS, f"--user-data-dir={profile}", *args],
            capture_output=True, text=True, timeout=TIMEOUT_S,
        )


def dump_dom(url: str, virtual_time_budget_ms: int = 10000, width: int | None = None, height: int = 900) -> str:
    """``width``: the window width in CSS pixels (Chromium's default when None)."""
    size = [f"--window-size={width},{height}"] if width else []
    proc = _run([*size, f"--virtual-time-budget={virtual_time_budget_ms}", "--dump-dom", url])
    if proc.returncode != 0 or "<html" not in proc.stdout:
        raise RuntimeError(f"chromium --dump-dom failed ({proc.returncode}): {proc.stderr[-2000:]}")
    return proc.stdout


def screenshot(url: str, out: Path, width: int = 1280, height: int = 2000) -> Path:
    proc = _run([f"--screenshot={out}", f"--window-size={width},{height}", "--virtual-time-budget=10000", url])
    if not out.is_file():
        raise RuntimeError(f"chromium --screenshot wrote nothing ({proc.returncode}): {proc.stderr[-2000:]}")
    return out


PROBE = """<!DOCTYPE html><html><head><meta charset="utf-8"></head><body style="margin:0">
<iframe id="page" src="report/index.html" style="border:0;width:{width}px;height:{height}px"></iframe>
<script>
var frame = document.getElementById("page");
frame.addEventListener("load", function () {{
  var inner = frame.contentDocument.body;
  for (var i = 0; i < inner.attributes.length; i++) {{
    var a = inner.attributes[i];
    if (a.name.indexOf("data-") === 0) document.body.setAttribute(a.name, a.value);
  }}
  document.body.setAttribute("data-probe", "done");
}});
</script></body></html>"""


def layout_at(folder: Path, width: int, height: int = 900) -> dict[str, str]:
    """The report page's layout facts (the ``data-*`` attributes its inline script sets on
    <body>) at a viewport ``width`` CSS pixels wide: the page is loaded in an iframe of that
    width, since headless Chromium's window is never narrower than 500 px."""
    import re

    with tempfile.TemporaryDirectory(prefix="report-probe-") as tmp:
        root = Path(tmp)
        (root / "report").symlink_to(folder.resolve(), target_is_directory=True)
        (root / "probe.html").write_text(PROBE.format(width=width, height=height))
        with serve(root) as url:
            dom = dump_dom(url + "probe.html", width=max(width + 40, 800), height=height)
    body = re.search(r"<body([^>]*)>", dom)
    return dict(re.findall(r'(data-[a-z-]+)="([^"]*)"', body.group(1) if body else ""))
