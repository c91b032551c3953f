"""The `harness` command line: help text and honest stubs."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from harness.cli import SUBCOMMANDS


def test_help_lists_every_subcommand() -> None:
    out = subprocess.run(
        [sys.executable, "-m", "harness", "--help"], capture_output=True, text=True, check=True
    ).stdout
    for name in SUBCOMMANDS:
        assert name in out, f"`harness --help` does not mention {name!r}"


def test_console_script_is_installed() -> None:
    exe = Path(sys.executable).with_name("harness")
    out = subprocess.run([str(exe), "--help"], capture_output=True, text=True, check=True).stdout
    assert "generate" in out and "verify" in out


def test_unknown_subcommand_is_an_error() -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "harness", "frobnicate"], capture_output=True, text=True
    )
    assert proc.returncode == 2
    assert "invalid choice" in proc.stderr
