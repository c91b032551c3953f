"""The checks besides the regression that decide a pipeline's exit status (issue 21):
did every run finish, did the physics verification pass, are the results fresh and
complete. Each is judged from the files the stages before it wrote (campaign.json,
verification.json, results.json) and the stages' exit statuses, and is one line of
the pipeline's output, one field of the nightly history line and one row of the
report's verdicts.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from harness.execution.campaign_manifest import CampaignStateError, RunState, load_manifest
from harness.regression.results_status import results_status

CheckVerdict = Literal["pass", "fail", "not run"]
CHECK_NAMES: tuple[str, ...] = ("runs", "verification", "results")


@dataclass(frozen=True)
class Check:
    name: str  # one of CHECK_NAMES
    verdict: CheckVerdict
    detail: str

    @property
    def failed(self) -> bool:
        return self.verdict == "fail"

    @property
    def line(self) -> str:
        word = {"pass": "PASS", "fail": "FAIL", "not run": "not run"}[self.verdict]
        return f"{self.name}: {word}, {self.detail}"


def runs_check(campaign: Path, stage_statuses: Sequence[tuple[str, int]]) -> Check:
    """Every run of campaign.json finished, and the run stage (`harness run`, or `harness
    submit` and the wait) exited 0."""
    problems = [f"`{command}` exited {status}" for command, status in stage_statuses if status != 0]
    try:
        manifest = load_manifest(campaign)
    except CampaignStateError as err:
        return Check("runs", "fail", f"campaign.json cannot be read ({err})")
    if manifest is None:
        detail = "; ".join(problems) or "the run stage exited 0"
        return Check("runs", "fail" if problems else "pass", f"{detail} (no campaign.json lists the runs)")
    records = list(manifest.runs.values())
    unfinished = [f"{r.case}/{r.run_id} ({r.state.value}" + (f", exit {r.exit_status}" if r.exit_status else "") + ")"
                  for r in records if r.state is not RunState.finished]
    finished = len(records) - len(unfinished)
    detail = f"{finished} of {len(records)} runs finished"
    if unfinished:
        detail += "; not finished: " + ", ".join(unfinished)
    if problems:
        detail += "; " + "; ".join(problems)
    return Check("runs", "fail" if unfinished or problems else "pass", detail)


def verification_check(campaign: Path, status: int | None) -> Check:
    """The verify stage's exit status (None: not run) and verification.json's checks."""
    if status is None:
        return Check("verification", "not run", "the physics verification was skipped (--no-verify, VERIFY=0)")
    path = campaign / "verification.json"
    try:
        checks = json.loads(path.read_text())
        failed = [str(c.get("name")) for c in checks if not c.get("passed")]
        counted = f"{len(checks) - len(failed)} of {len(checks)} checks passed"
    except (OSError, ValueError, AttributeError, TypeError):
        failed, counted = [], f"no readable {path}"
    if status == 0 and not failed and not counted.startswith("no readable"):
        return Check("verification", "pass", counted)
    detail = counted + (f"; failed: {', '.join(failed)}" if failed else "")
    if status != 0:
        detail += f"; `harness verify` exited {status}"
    return Check("verification", "fail", detail)


def results_check(campaign: Path) -> Check:
    """results.json fresh and complete (harness/regression/results_status.py)."""
    path = campaign / "results.json"
    try:
        results = json.loads(path.read_text())
    except (OSError, ValueError) as err:
        return Check("results", "fail", f"no readable {path} (the post-processing failed: {err})")
    status = results_status(results if isinstance(results, dict) else {})
    return Check("results", "pass" if status.passed else "fail", "; ".join(status.lines()))
