"""Where the report stage finds things: repository, data directory, outputs, spec files."""

from __future__ import annotations

import os
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent
DATA_DIR_ENV = "HARNESS_DATA_DIR"


def data_dir() -> Path | None:
    """The experimental data directory: $HARNESS_DATA_DIR, else ../shared/validation-data.

    Returns None when neither exists, so callers can say "no data directory".
    """
    configured = os.environ.get(DATA_DIR_ENV)
    if configured:
        path = Path(configured)
        return path if path.is_dir() else None
    default = REPO_ROOT.parent / "shared" / "validation-data"
    return default if default.is_dir() else None


def default_out_dir(campaign_name: str) -> Path:
    return REPO_ROOT / "report" / "out" / campaign_name


def resolve_spec_file(spec_file: str, campaign_dir: Path) -> Path:
    """A spec path from run.json: absolute, else relative to the repository root
    (how `harness generate` writes it), else relative to the campaign folder."""
    path = Path(spec_file)
    if path.is_absolute():
        return path
    for base in (REPO_ROOT, campaign_dir, campaign_dir.parent):
        candidate = base / path
        if candidate.is_file():
            return candidate
    return REPO_ROOT / path
