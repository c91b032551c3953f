"""harness/progress.py: a bar on a terminal, plain periodic lines elsewhere."""

from __future__ import annotations

import io
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import pytest

from harness.progress import Progress, iterate, write

REPO_ROOT = Path(__file__).resolve().parent.parent


def test_plain_lines_to_a_file(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("HARNESS_PROGRESS_INTERVAL_S", "0.05")
    out = io.StringIO()
    bar = Progress(2.0, "muller/U0.6", unit="s", file=out)
    assert not bar.is_bar
    for t in (0.5, 1.0, 1.5, 2.5):  # past the total: capped
        time.sleep(0.06)
        bar.advance_to(t)
    write("a message", out)
    bar.close()
    text = out.getvalue()
    assert "\r" not in text and "\x1b[" not in text
    lines = text.splitlines()
    assert lines[0] == "muller/U0.6: 0% 0/2 s (0 s elapsed)"
    assert [re.match(r"muller/U0\.6: (\d+)% ", line).group(1) for line in lines if line.startswith("muller")] == [
        "0", "25", "50", "75", "100", "100"]
    assert "a message" in lines


def test_lines_are_periodic_not_per_update(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("HARNESS_PROGRESS_INTERVAL_S", "3600")
    out = io.StringIO()
    bar = Progress(1000, "campaign", unit="run", file=out)
    for _ in range(1000):
        bar.update(1)
    bar.close()
    assert out.getvalue().splitlines() == ["campaign: 0% 0/1000 run (0 s elapsed)",
                                           "campaign: 100% 1000/1000 run (0 s elapsed)"]


def test_iterate_prints_nothing_when_the_loop_fails(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("HARNESS_PROGRESS_INTERVAL_S", "3600")
    out = io.StringIO()
    assert list(iterate([1, 2, 3], "writing smoke", "run", file=out)) == [1, 2, 3]
    assert out.getvalue() == "writing smoke: 100% 3/3 run (0 s elapsed)\n"
    failed = io.StringIO()
    with pytest.raises(ValueError):
        for i in iterate([1, 2, 3], "seeding smoke", "run", file=failed):
            if i == 2:
                raise ValueError("bed does not fit")
    assert failed.getvalue() == ""  # the error is the one line the user sees


def test_a_terminal_gets_a_bar() -> None:
    master, slave = os.openpty()
    try:
        with os.fdopen(slave, "w") as tty:
            bar = Progress(1.0, "run", unit="s", file=tty)
            assert bar.is_bar
            bar.advance_to(1.0)
            bar.close()
        os.set_blocking(master, False)
        chunks = []
        while True:
            try:
                chunk = os.read(master, 65536)
            except (BlockingIOError, OSError):  # nothing more; EIO once the terminal side is closed
                break
            if not chunk:
                break
            chunks.append(chunk)
        drawn = b"".join(chunks).decode(errors="replace")
    finally:
        os.close(master)
    assert "\r" in drawn and "100%" in drawn


@pytest.mark.timeout(300)
def test_generate_to_a_pipe_has_no_cursor_codes(tmp_path: Path) -> None:
    proc = subprocess.run([sys.executable, "-m", "harness", "generate", "--tier", "smoke", "--case", "muller",
                           "--out", str(tmp_path / "smoke")], capture_output=True, text=True, timeout=300,
                          cwd=REPO_ROOT)
    assert proc.returncode == 0, proc.stderr
    output = proc.stdout + proc.stderr
    assert "\r" not in output and "\x1b[" not in output, repr(output)
    assert re.search(r"^writing smoke: 100% 2/2 run ", proc.stderr, re.M), proc.stderr
