"""The user service + timer that run `make nightly` on a plain Linux box.

``python -m harness.pipeline.systemd install`` (what `make install-nightly` runs)
renders ``units/cfddem-nightly.{service,timer}`` for this checkout into the user
unit folder (default ``${XDG_CONFIG_HOME:-~/.config}/systemd/user``), checks them
with ``systemd-analyze --user verify`` and, when a user systemd manager is running,
enables the timer. Root is not needed. For the timer to fire while nobody is logged
in, the machine's administrator runs ``loginctl enable-linger <user>`` once.
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from harness.pipeline.history import nightly_root

REPO_ROOT = Path(__file__).resolve().parents[2]
UNIT_TEMPLATES = Path(__file__).resolve().parent / "units"
SERVICE, TIMER = "cfddem-nightly.service", "cfddem-nightly.timer"
DEFAULT_ON_CALENDAR = "*-*-* 01:00:00"
# The nightly tier is sized for 2 h on 2 cores (cases/README.md); 6 h leaves room for
# a slower machine without letting a hung night block the next one.
DEFAULT_TIMEOUT = "6h"


def default_unit_dir() -> Path:
    config = os.environ.get("XDG_CONFIG_HOME") or str(Path.home() / ".config")
    return Path(config) / "systemd" / "user"


def render_units(repo: Path, nightly_root_dir: Path, on_calendar: str = DEFAULT_ON_CALENDAR,
                 timeout: str = DEFAULT_TIMEOUT, make: str | None = None) -> dict[str, str]:
    """The two unit files' text for this checkout (pure: nothing is written)."""
    make_path = make or shutil.which("make") or "/usr/bin/make"
    values = {"@REPO@": str(repo), "@NIGHTLY_ROOT@": str(nightly_root_dir), "@MAKE@": make_path,
              "@ON_CALENDAR@": on_calendar, "@TIMEOUT@": timeout}
    out = {}
    for name in (SERVICE, TIMER):
        text = (UNIT_TEMPLATES / name).read_text()
        for key, value in values.items():
            text = text.replace(key, value)
        if "@" in "".join(line for line in text.splitlines() if not line.startswith("#")):
            raise ValueError(f"{name}: unfilled placeholder")
        out[name] = text
    return out


def verify_units(unit_dir: Path) -> subprocess.CompletedProcess[str]:
    """``systemd-analyze --user verify`` on the installed units (syntax, calendar
    expression, ExecStart executable). It needs a runtime folder, not a running
    user manager: a private one is made for the check."""
    with tempfile.TemporaryDirectory(prefix="systemd-runtime-") as runtime:
        os.chmod(runtime, 0o700)
        env = dict(os.environ, XDG_RUNTIME_DIR=runtime)
        return subprocess.run(
            ["systemd-analyze", "--user", "verify", str(unit_dir / SERVICE), str(unit_dir / TIMER)],
            capture_output=True, text=True, env=env, check=False,
        )


def user_manager_running() -> bool:
    proc = subprocess.run(["systemctl", "--user", "is-system-running"], capture_output=True, text=True,
                          check=False)
    return proc.stdout.strip() in {"running", "degraded", "starting"}


def install(unit_dir: Path, nightly_root_dir: Path, on_calendar: str, enable: bool) -> int:
    units = render_units(REPO_ROOT, nightly_root_dir, on_calendar)
    unit_dir.mkdir(parents=True, exist_ok=True)
    for name, text in units.items():
        (unit_dir / name).write_text(text)
    check = verify_units(unit_dir)
    if check.returncode != 0:
        print(f"install-nightly: systemd-analyze verify failed:\n{check.stdout}{check.stderr}", file=sys.stderr)
        return 1
    print(f"install-nightly: {unit_dir / SERVICE} and {unit_dir / TIMER} (verified; runs "
          f"`make -C {REPO_ROOT} nightly` at {on_calendar}, campaigns under {nightly_root_dir})")
    if not enable:
        return 0
    if not user_manager_running():
        print("install-nightly: no user systemd manager is running here; after logging in run\n"
              f"  systemctl --user daemon-reload && systemctl --user enable --now {TIMER}\n"
              f"and, so that it fires while nobody is logged in: loginctl enable-linger {os.environ.get('USER', '$USER')}")
        return 0
    for cmd in (["systemctl", "--user", "daemon-reload"], ["systemctl", "--user", "enable", "--now", TIMER]):
        proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
        if proc.returncode != 0:
            print(f"install-nightly: {' '.join(cmd)} failed: {proc.stderr.strip()}", file=sys.stderr)
            return 1
    print(f"install-nightly: {TIMER} enabled (`systemctl --user list-timers` shows the next run)")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="install the nightly regression's systemd user units")
    sub = parser.add_subparsers(dest="action", required=True)
    p = sub.add_parser("install", help="render, verify and (when possible) enable the units")
    p.add_argument("--unit-dir", type=Path, default=None, help="default: ~/.config/systemd/user")
    p.add_argument("--nightly-root", type=Path, default=None, help="default: $NIGHTLY_ROOT or campaigns/nightly")
    p.add_argument("--on-calendar", default=DEFAULT_ON_CALENDAR, help=f"systemd calendar time (default {DEFAULT_ON_CALENDAR!r})")
    p.add_argument("--no-enable", action="store_true", help="only write and verify the units")
    args = parser.parse_args(argv)
    return install(args.unit_dir or default_unit_dir(), (args.nightly_root or nightly_root()).resolve(),
                   args.on_calendar, enable=not args.no_enable)


if __name__ == "__main__":
    raise SystemExit(main())
