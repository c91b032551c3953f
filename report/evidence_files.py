"""The committed evidence's files: where a piece came from (its ``command`` file's commit
and date) and the figures shown from it; shared by report/evidence.py and
report/study_evidence.py."""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from report.paths import REPO_ROOT

SECOND_CODE = "second_code.json"

_COMMIT = re.compile(r"\b(?:commit|main at|at)\s+([0-9a-f]{7,40})\b")
_DATE = re.compile(r"\b(\d{4}-\d{2}-\d{2})\b")


@dataclass(frozen=True)
class Provenance:
    """Where a piece of evidence came from: its file, and the commit and date its
    ``command`` file names (the first commit, the latest date)."""

    file: str  # relative to the repository when inside it
    command: str  # the command file's text ("" when there is none)
    commit: str | None
    date: str | None

    @property
    def label(self) -> str:
        parts = [f"commit {self.commit}" if self.commit else "commit not recorded",
                 self.date or "date not recorded"]
        return ", ".join(parts)


def read_json(path: Path) -> Any:
    """A committed JSON file, or None when it is missing or does not parse (the report says so)."""
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError):
        return None


def relative_path(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(REPO_ROOT))
    except ValueError:
        return str(path)


def read_provenance(file: Path) -> Provenance:
    command_file = file.parent / "command"
    text = command_file.read_text() if command_file.is_file() else ""
    commit = _COMMIT.search(text)
    dates = sorted(_DATE.findall(text))
    return Provenance(relative_path(file), text.strip(), commit.group(1) if commit else None, dates[-1] if dates else None)


@dataclass(frozen=True)
class EvidenceFigure:
    file: str  # relative to the report folder
    caption: str
