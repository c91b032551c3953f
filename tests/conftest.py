"""Shared pytest fixtures."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parent.parent
ARTIFACTS = REPO_ROOT / "tests" / "artifacts"


@pytest.hookimpl(tryfirst=True)
def pytest_configure(config: pytest.Config) -> None:
    """Temporary folders private to this pytest process (issue 22): without
    --basetemp, pytest uses /tmp/pytest-of-<user>/pytest-current, shared with every
    other run of the same user on the machine (and pruned by them)."""
    if config.option.basetemp is None and not hasattr(config, "workerinput"):
        config.option.basetemp = tempfile.mkdtemp(prefix=f"harness-pytest-{os.getpid()}-")


@pytest.fixture
def artifacts_dir() -> Path:
    """A kept folder for files a person may want to look at after the run."""
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    return ARTIFACTS


@pytest.fixture(autouse=True, scope="session")
def _without_this_machines_cost_calibration(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    """Every test prices runs as a fresh machine does (harness/cost/calibration_file.py: no
    default file, the documented fallback) unless it names a calibration itself, so the
    suite does not depend on whatever `harness calibrate` last wrote on this machine."""
    patch = pytest.MonkeyPatch()
    patch.setenv("XDG_CACHE_HOME", str(tmp_path_factory.mktemp("xdg-cache")))
    patch.delenv("HARNESS_COST_CALIBRATION", raising=False)
    yield
    patch.undo()


@pytest.fixture(scope="session")
def fixture_data_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A data directory filled by the harness's own fetch (SHA-256 checked) from a small
    fixture in the upstream's format served on loopback (tests/fixtures/upstream_data.py):
    the data-driven postproc and report tests run on any clone, without the real data."""
    from fixtures.upstream_data import fetched_data_dir

    return fetched_data_dir(tmp_path_factory.mktemp("fixture-data"))
