"""A test that needs a C++ binary fails, with a message naming it and `make setup`, when the
binary is not built (tests/fixtures/built.py; issue 21: they used to skip, so a broken build
left the suite green). A real pytest session on a test that requires a binary that does not exist."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parent

PROBE = '''
from fixtures.built import needs_built, require_built


def test_requires_a_binary():
    require_built("noSuchBinaryTest")


@needs_built("noSuchSolverFoam")
def test_decorated():
    pass
'''


@pytest.mark.timeout(300)
def test_a_missing_binary_fails_naming_it_and_make_setup(tmp_path: Path) -> None:
    """Caught when require_built skips again (the session then exits 0 with 2 skipped)."""
    (tmp_path / "test_probe.py").write_text(PROBE)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(TESTS), str(TESTS.parent)])}
    proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-rf",
                           "--rootdir", str(tmp_path), str(tmp_path / "test_probe.py")],
                          capture_output=True, text=True, env=env, cwd=tmp_path, timeout=240)
    assert proc.returncode == 1, proc.stdout + proc.stderr
    assert "2 failed" in proc.stdout and "skipped" not in proc.stdout, proc.stdout
    for name in ("noSuchBinaryTest", "noSuchSolverFoam"):
        assert f"{name} is not built (" in proc.stdout, proc.stdout
    assert proc.stdout.count("run `make setup` (it builds coupling/ with coupling/Allwmake)") >= 2, proc.stdout
