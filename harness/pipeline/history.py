"""The nightly history index: one JSON line per night.

Each night's campaign is kept in its own folder ``<root>/<YYYY-MM-DD>-<commit>/``
(root: ``$NIGHTLY_ROOT``, default ``campaigns/nightly``) and, once it is post-processed
(before its report, whose trend plots end with it), summarised in ``<root>/history.jsonl``:

* when and what: date, commit, host, tier, campaign folder;
* the machine's calibration (``calibration.json`` of the campaign, when present)
  so that wall times of nights on different machines can be compared;
* the regression verdict (``comparison.json``): pass / fail / none and the number
  of flagged items;
* the verdict of each other check of the night (harness/pipeline/night_checks.py):
  ``runs`` (every run finished), ``verification`` (the physics checks) and
  ``results`` (fresh and complete), each pass / fail / not run (null: not recorded);
* per run: wall time, wall time in calibration units, and its headline quantities
  with their 95 % CIs (see :func:`headline`).

The index is only appended to (one ``write`` of one line under an exclusive lock),
so a killed night leaves every earlier line intact; a line that does not parse is
reported by :func:`read_history`, never silently dropped.
"""

from __future__ import annotations

import fcntl
import json
import math
import os
import socket
import subprocess
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict

REPO_ROOT = Path(__file__).resolve().parents[2]
HISTORY_FILE = "history.jsonl"
NIGHTLY_ROOT_ENV = "NIGHTLY_ROOT"


class HistoryError(RuntimeError):
    """The history index or a campaign file cannot be read."""


CheckVerdict = Literal["pass", "fail", "not run"]


class Headline(BaseModel):
    """One quantity of a run reduced to a number with its CI (see :func:`headline`)."""

    model_config = ConfigDict(extra="forbid")
    name: str
    quantity: str
    unit: str | None
    reduction: Literal["scalar", "profile mean", "last sample"]
    mean: float | None
    ci95: float | None


class RunEntry(BaseModel):
    model_config = ConfigDict(extra="forbid")
    case: str
    run_id: str
    state: str | None
    wall_time_s: float | None
    calibrated_wall_time: float | None  # wall time / calibration seconds
    headlines: list[Headline]


class NightEntry(BaseModel):
    model_config = ConfigDict(extra="forbid")
    schema_version: int = 1
    date: str  # YYYY-MM-DD (UTC) of the night
    recorded_at: str  # ISO time the line was written
    commit: str
    host: str
    tier: str
    campaign: str
    calibration_s: float | None
    calibration: dict[str, Any] | None
    verdict: Literal["pass", "fail", "none"]
    n_flagged: int | None
    runs: list[RunEntry]
    # The night's other checks (issue 21); null in lines written before they were recorded.
    runs_verdict: CheckVerdict | None = None
    verification_verdict: CheckVerdict | None = None
    results_verdict: CheckVerdict | None = None

    @property
    def failed_checks(self) -> list[str]:
        """The checks of the night that failed, the regression included."""
        checks = {"runs": self.runs_verdict, "verification": self.verification_verdict,
                  "results": self.results_verdict, "regression": self.verdict}
        return [name for name, verdict in checks.items() if verdict == "fail"]


def nightly_root() -> Path:
    """Where the nightly campaigns and history.jsonl live ($NIGHTLY_ROOT or campaigns/nightly)."""
    configured = os.environ.get(NIGHTLY_ROOT_ENV)
    return Path(configured) if configured else REPO_ROOT / "campaigns" / "nightly"


def git_commit(repo: Path = REPO_ROOT) -> str:
    proc = subprocess.run(["git", "rev-parse", "--short=10", "HEAD"], cwd=repo,
                          capture_output=True, text=True, check=False)
    return proc.stdout.strip() if proc.returncode == 0 and proc.stdout.strip() else "unknown"


def night_folder_name(date: str, commit: str) -> str:
    """``<YYYY-MM-DD>-<commit>``: a rerun the same night on the same commit resumes
    the same folder; a new commit or a new night gets its own."""
    return f"{date}-{commit}"


def _finite(values: list[Any]) -> list[float]:
    return [float(v) for v in values if isinstance(v, (int, float)) and math.isfinite(v)]


def headline(quantity: dict[str, Any]) -> Headline:
    """A quantity as one number with a CI, for trends across nights.

    scalar: its mean and ci95; profile: the average over its points of the mean and
    of the ci95 (an indicator of the profile's level and resolution, not a
    statistic of its own); curve: the last sample (the state at the end of the run).
    """
    mean, ci = quantity.get("mean"), quantity.get("ci95")
    kind = quantity.get("kind")
    base = {"name": str(quantity.get("name")), "quantity": str(quantity.get("quantity") or quantity.get("name")),
            "unit": quantity.get("unit")}
    if not isinstance(mean, list):
        return Headline(**base, reduction="scalar",
                        mean=float(mean) if isinstance(mean, (int, float)) else None,
                        ci95=float(ci) if isinstance(ci, (int, float)) else None)
    if kind == "curve":
        last = next((i for i in range(len(mean) - 1, -1, -1) if _finite([mean[i]])), None)
        ci_last = ci[last] if isinstance(ci, list) and last is not None and last < len(ci) else None
        return Headline(**base, reduction="last sample",
                        mean=None if last is None else float(mean[last]),
                        ci95=float(ci_last) if _finite([ci_last]) else None)
    means, cis = _finite(mean), _finite(ci if isinstance(ci, list) else [])
    return Headline(**base, reduction="profile mean",
                    mean=sum(means) / len(means) if means else None,
                    ci95=sum(cis) / len(cis) if cis else None)


def _read_json(path: Path) -> dict[str, Any] | None:
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as err:
        raise HistoryError(f"{path}: not readable JSON ({err})") from err
    if not isinstance(data, dict):
        raise HistoryError(f"{path}: not a JSON object")
    return data


def calibration_seconds(calibration: dict[str, Any] | None) -> float | None:
    """The calibration's reference time in seconds (``seconds`` key), if any."""
    if not calibration:
        return None
    value = calibration.get("seconds")
    return float(value) if isinstance(value, (int, float)) and value > 0 else None


def checks_from_files(results: dict[str, Any], verification: Any) -> dict[str, CheckVerdict | None]:
    """The night's checks as far as its files tell them (a line written by hand, without the
    pipeline's verdicts): runs from the run states in results.json, verification from
    verification.json, results from its completeness and provenance."""
    from harness.regression.results_status import results_status

    states = [r.get("state") for r in results.get("runs", []) if r.get("state") is not None]
    runs: CheckVerdict | None = None if not states else ("pass" if all(s == "finished" for s in states) else "fail")
    checks: CheckVerdict | None = None
    if isinstance(verification, list):
        checks = "pass" if all(isinstance(c, dict) and c.get("passed") for c in verification) else "fail"
    return {"runs": runs, "verification": checks, "results": "pass" if results_status(results).passed else "fail"}


def night_entry(campaign: Path, *, date: str, commit: str, host: str | None = None,
                verdict_status: int | None = None,
                checks: dict[str, CheckVerdict | None] | None = None) -> NightEntry:
    """The history line of a finished night, from the campaign's files.

    ``verdict_status`` is `harness compare`'s exit status (0 pass, 1 fail, other:
    none); without it the verdict is read from ``comparison.json``. ``checks``: the
    pipeline's verdicts of runs, verification and results; one not given is read
    from the files (:func:`checks_from_files`).
    """
    results = _read_json(campaign / "results.json")
    if results is None:
        raise HistoryError(f"{campaign / 'results.json'}: missing (run `harness report` first)")
    comparison = _read_json(campaign / "comparison.json")
    calibration = _read_json(campaign / "calibration.json")
    cal_s = calibration_seconds(calibration)
    if verdict_status is None:
        verdict = "none" if comparison is None else ("pass" if comparison.get("passed") else "fail")
    else:
        verdict = {0: "pass", 1: "fail"}.get(verdict_status, "none")
    runs = []
    for r in results.get("runs", []):
        wall = r.get("wall_time_s")
        wall = float(wall) if isinstance(wall, (int, float)) else None
        runs.append(RunEntry(
            case=str(r.get("case")), run_id=str(r.get("run_id")), state=r.get("state"),
            wall_time_s=wall,
            calibrated_wall_time=None if wall is None or cal_s is None else wall / cal_s,
            headlines=[headline(q) for q in r.get("quantities", [])],
        ))
    verification_file = campaign / "verification.json"
    try:
        verification = json.loads(verification_file.read_text()) if verification_file.is_file() else None
    except (OSError, json.JSONDecodeError):
        verification = []  # unreadable: the verification did not pass
    given = {k: v for k, v in (checks or {}).items() if v is not None}
    judged = {**checks_from_files(results, verification), **given}
    return NightEntry(
        date=date, recorded_at=datetime.now(timezone.utc).isoformat(timespec="seconds"),
        commit=commit, host=host or socket.gethostname(), tier=str(results.get("tier")),
        campaign=str(campaign), calibration_s=cal_s, calibration=calibration, verdict=verdict,
        n_flagged=comparison.get("n_failed") if comparison else None, runs=runs,
        runs_verdict=judged["runs"], verification_verdict=judged["verification"],
        results_verdict=judged["results"],
    )


def append_entry(root: Path, entry: NightEntry) -> Path:
    """Append one line to ``<root>/history.jsonl`` (created when absent)."""
    root.mkdir(parents=True, exist_ok=True)
    path = root / HISTORY_FILE
    line = entry.model_dump_json() + "\n"
    with path.open("a") as out:
        fcntl.flock(out, fcntl.LOCK_EX)
        out.write(line)
        out.flush()
        os.fsync(out.fileno())
    return path


def read_history(root: Path, last: int | None = None) -> tuple[list[NightEntry], list[str]]:
    """The nights of ``<root>/history.jsonl`` in file order (the last ``last`` of
    them) and a list of problems (``file:line: reason``) for lines that do not parse."""
    path = root / HISTORY_FILE
    if not path.is_file():
        raise HistoryError(f"{path}: no history yet (written by `make nightly`)")
    nights: list[NightEntry] = []
    problems: list[str] = []
    for number, text in enumerate(path.read_text().splitlines(), start=1):
        if not text.strip():
            continue
        try:
            nights.append(NightEntry.model_validate_json(text))
        except ValueError as err:
            problems.append(f"{path}:{number}: not a history line ({str(err).splitlines()[0]})")
    return (nights[-last:] if last else nights), problems


def main(argv: list[str] | None = None) -> int:
    """``python -m harness.pipeline.history CAMPAIGN [--verdict-status N]``: append the
    night to the history of its root (the campaign's parent folder)."""
    import argparse
    import sys

    parser = argparse.ArgumentParser(description="append a finished nightly campaign to its history index")
    parser.add_argument("campaign", type=Path)
    parser.add_argument("--verdict-status", type=int, help="exit status of `harness compare`")
    parser.add_argument("--commit", default=None)
    for name in ("runs", "verification", "results"):
        parser.add_argument(f"--{name}", choices=["pass", "fail", "not run"], default=None,
                            help=f"the pipeline's verdict of the night's {name} (default: read from the files)")
    args = parser.parse_args(argv)
    campaign = args.campaign.resolve()
    date = campaign.name[:10] if campaign.name[:4].isdigit() else datetime.now(timezone.utc).date().isoformat()
    try:
        entry = night_entry(campaign, date=date, commit=args.commit or git_commit(),
                            verdict_status=args.verdict_status,
                            checks={"runs": args.runs, "verification": args.verification, "results": args.results})
        path = append_entry(campaign.parent, entry)
    except HistoryError as err:
        print(f"history: {err}", file=sys.stderr)
        return 2
    failed = entry.failed_checks
    print(f"history: appended {entry.date} {entry.commit} (regression {entry.verdict}; "
          f"{'failed: ' + ', '.join(failed) if failed else 'no check failed'}) to {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
