"""Read the nightly history index (``history.jsonl``) for the regression chapter's trends.

The file is written by the nightly pipeline (README, "The nightly regression"): one
JSON object per night with its date, commit, verdict, number of flagged items and,
per run, the wall time in calibration units and the headline quantities with their
95 % CIs. The report reads it as a file and takes only what it plots: a line that is
not a JSON object or has no ``date`` is a problem (listed in the chapter, never
dropped silently); any other field that is absent or of the wrong type is "not
recorded" (``None``), so an older or partial line still shows what it has.

Where: ``--history FILE`` of ``harness report``, else ``history.jsonl`` in the
campaign folder's parent (a nightly campaign ``<root>/<YYYY-MM-DD>-<commit>/``
lives in the nightly root beside it). A campaign with neither has no history.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from report.campaign import CampaignError

HISTORY_FILE = "history.jsonl"
TREND_NIGHTS = 30  # nights shown by the regression chapter's trend plots
DATE = re.compile(r"^\d{4}-\d{2}-\d{2}$")
# The history line fields "<name>_verdict" of the checks besides the regression (harness/pipeline/night_checks.py).
CHECKS = ("runs", "verification", "results")


@dataclass(frozen=True)
class TrendHeadline:
    name: str
    quantity: str | None  # canonical quantity name (axis label); None: not recorded
    unit: str | None
    reduction: str | None
    mean: float | None  # None: not recorded that night
    ci95: float | None


@dataclass(frozen=True)
class TrendRun:
    case: str
    run_id: str
    calibrated_wall_time: float | None  # wall time / calibration seconds; None: not recorded
    headlines: list[TrendHeadline]

    @property
    def key(self) -> str:
        return f"{self.case}/{self.run_id}"


@dataclass(frozen=True)
class Night:
    line: int  # line number in history.jsonl
    date: str
    commit: str | None
    host: str | None
    campaign: str | None
    verdict: str | None  # "pass", "fail", "none"; None: not recorded
    n_flagged: int | None
    calibration_s: float | None
    runs: list[TrendRun]
    # the night's other checks (runs, verification, results): "pass", "fail", "not run"; None: not recorded
    checks: dict[str, str | None] = field(default_factory=dict)

    @property
    def failed_checks(self) -> list[str]:
        return [name for name, verdict in self.checks.items() if verdict == "fail"]

    @property
    def flagged(self) -> bool:
        """The night failed: its regression verdict failed or counted flagged items, or a
        run, the verification or the results (fresh and complete) failed."""
        return self.verdict == "fail" or (self.n_flagged or 0) > 0 or bool(self.failed_checks)

    @property
    def label(self) -> str:
        return f"{self.date} ({self.commit})" if self.commit else self.date


@dataclass
class History:
    path: Path
    nights: list[Night]  # the last TREND_NIGHTS (or ``last``) readable nights, in file order
    n_total: int  # readable nights in the file
    problems: list[str] = field(default_factory=list)  # "history.jsonl:LINE: reason"

    @property
    def flagged(self) -> list[Night]:
        return [n for n in self.nights if n.flagged]

    def night_of(self, campaign_dir: Path) -> Night | None:
        """The last night of the window recorded for ``campaign_dir`` (by its folder path)."""
        target = campaign_dir.resolve()
        return next((n for n in reversed(self.nights)
                     if n.campaign is not None and Path(n.campaign).resolve() == target), None)


def _number(value: Any) -> float | None:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value) if math.isfinite(value) else None


def _text(value: Any) -> str | None:
    return value if isinstance(value, str) and value.strip() else None


def _headline(data: Any) -> TrendHeadline | None:
    if not isinstance(data, dict) or _text(data.get("name")) is None:
        return None
    return TrendHeadline(name=data["name"], quantity=_text(data.get("quantity")), unit=_text(data.get("unit")), reduction=_text(data.get("reduction")),
                         mean=_number(data.get("mean")), ci95=_number(data.get("ci95")))


def _run(data: Any) -> TrendRun | None:
    if not isinstance(data, dict) or _text(data.get("case")) is None or _text(data.get("run_id")) is None:
        return None
    headlines = data.get("headlines") if isinstance(data.get("headlines"), list) else []
    return TrendRun(case=data["case"], run_id=data["run_id"],
                    calibrated_wall_time=_number(data.get("calibrated_wall_time")),
                    headlines=[h for h in (_headline(x) for x in headlines) if h is not None])


def parse_night(text: str, line: int) -> Night:
    """One history line; ValueError when it is not a night (no JSON object, no date)."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as err:
        raise ValueError(f"not JSON ({err.msg})") from None
    if not isinstance(data, dict):
        raise ValueError("not a JSON object")
    date = data.get("date")
    if not isinstance(date, str) or not DATE.match(date):
        raise ValueError("no date (YYYY-MM-DD)")
    flagged = data.get("n_flagged")
    runs = data.get("runs") if isinstance(data.get("runs"), list) else []
    return Night(
        line=line, date=date, commit=_text(data.get("commit")), host=_text(data.get("host")),
        campaign=_text(data.get("campaign")),
        verdict=data.get("verdict") if data.get("verdict") in ("pass", "fail", "none") else None,
        n_flagged=flagged if isinstance(flagged, int) and not isinstance(flagged, bool) else None,
        calibration_s=_number(data.get("calibration_s")),
        runs=[r for r in (_run(x) for x in runs) if r is not None],
        checks={name: (data.get(f"{name}_verdict") if data.get(f"{name}_verdict") in ("pass", "fail", "not run")
                       else None) for name in CHECKS},
    )


def read_history(path: Path, last: int = TREND_NIGHTS) -> History:
    """The last ``last`` readable nights of ``path`` and the problems of its other lines."""
    nights: list[Night] = []
    problems: list[str] = []
    try:
        lines = path.read_text().splitlines()
    except (OSError, UnicodeDecodeError) as err:
        return History(path, [], 0, [f"{path}: not readable ({err})"])
    for number, text in enumerate(lines, start=1):
        if not text.strip():
            continue
        try:
            nights.append(parse_night(text, number))
        except ValueError as err:
            problems.append(f"{path.name}:{number}: {err}; line left out")
    return History(path, nights[-last:] if last > 0 else nights, len(nights), problems)


def locate_history(campaign_dir: Path, explicit: Path | None = None) -> Path | None:
    """``explicit`` when given, else ``<campaign_dir>/../history.jsonl`` when it exists."""
    if explicit is not None:
        if not explicit.is_file():
            raise CampaignError(f"history file {explicit} does not exist")
        return explicit
    beside = campaign_dir.resolve().parent / HISTORY_FILE
    return beside if beside.is_file() else None
