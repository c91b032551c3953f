"""Checking a campaign's state files before a command acts on them.

A disk that filled up or a process killed mid-write can leave ``campaign.json``, a
``run.json`` or a ``harness-run.json`` empty, cut short or not JSON at all, or
missing. Every command that reads campaign state (status, run, submit, report,
compare) checks them first, so that such a file is answered with one line naming it
and what is wrong (exit status 2) before anything is written or submitted.

A missing file is an error only when the campaign says it should be there: no
``campaign.json`` while run folders hold a ``harness-run.json`` (the runs were
started, and starting them writes the manifest first), and no ``run.json`` in a run
folder that campaign.json lists or that holds a ``harness-run.json``. A freshly
generated campaign has run.json files and nothing else, and is fine.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from harness.execution.campaign_manifest import MANIFEST_NAME, CampaignStateError, Manifest
from harness.execution.run_state import RUN_JSON, STATE_FILE, RunFolderError, RunStateFile, load_run_spec

__all__ = ["CampaignStateError", "check_campaign_state", "read_json_file"]

def first_validation_error(err: ValidationError) -> str:
    first = err.errors()[0]
    where = ".".join(str(p) for p in first["loc"])
    return f"key {where!r}: {first['msg']}" if where else first["msg"]


def read_json_file(path: Path) -> Any:
    """The JSON in ``path``, or a CampaignStateError saying in one line what is wrong."""
    try:
        raw = Path(path).read_bytes()
    except FileNotFoundError:
        raise CampaignStateError(f"{path}: missing") from None
    except OSError as err:
        raise CampaignStateError(f"{path}: cannot be read ({err.strerror})") from None
    if not raw.strip():
        raise CampaignStateError(f"{path}: empty file (cut short when it was written? the disk may be full)")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        raise CampaignStateError(f"{path}: not JSON: byte {err.start} is not UTF-8 text") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as err:
        if _ends_inside(text):
            body = text.rstrip()
            line = body.count("\n") + 1
            column = len(body) - (body.rfind("\n") + 1)
            raise CampaignStateError(
                f"{path}: not valid JSON: it stops at line {line} column {column} before the JSON is "
                "complete (cut short when it was written? the disk may be full)") from None
        raise CampaignStateError(
            f"{path}: not valid JSON: {err.msg} at line {err.lineno} column {err.colno}") from None


def _ends_inside(text: str) -> bool:
    """Whether ``text`` ends inside a string or with a bracket still open: the shape of
    a JSON document whose write stopped half-way."""
    depth, in_string, escaped = 0, False, False
    for ch in text:
        if in_string:
            if escaped:
                escaped = False
            elif ch == "\\":
                escaped = True
            elif ch == '"':
                in_string = False
        elif ch == '"':
            in_string = True
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
    return in_string or depth > 0


def _json_object(path: Path) -> dict[str, Any]:
    data = read_json_file(path)
    if not isinstance(data, dict):
        raise CampaignStateError(f"{path}: not a JSON object but a JSON {type(data).__name__}")
    return data


def listed_run_folders(campaign: Path, manifest: dict[str, Any]) -> list[Path]:
    """The run folders campaign.json has records of: the keys of its "runs" mapping
    (run folders relative to the campaign), or case/run_id of the entries of a list."""
    runs = manifest.get("runs")
    keys: list[str] = []
    if isinstance(runs, dict):
        keys = [str(k) for k in runs if "/" in str(k)]
    elif isinstance(runs, list):
        keys = [f"{e['case']}/{e['run_id']}" for e in runs
                if isinstance(e, dict) and "case" in e and "run_id" in e]
    return [Path(campaign) / key for key in keys]


def check_campaign_state(campaign: Path, harness_schema: bool = True) -> None:
    """Raise CampaignStateError (one line) when a state file of ``campaign`` is missing,
    cut short or not JSON; nothing is written.

    ``harness_schema``: also validate campaign.json, run.json and harness-run.json
    against what `harness run|submit|status` need (contracts/RUN_FOLDER.md,
    harness/execution/README.md); the report reads those files more loosely.
    """
    campaign = Path(campaign)
    folders = {p.parent for pattern in (f"*/*/{RUN_JSON}", f"*/*/{STATE_FILE}") for p in campaign.glob(pattern)}
    started = sorted(p for p in folders if (p / STATE_FILE).exists())
    manifest_file = campaign / MANIFEST_NAME
    listed: set[Path] = set()
    if manifest_file.exists() or manifest_file.is_symlink():
        manifest = _json_object(manifest_file)
        if harness_schema:
            try:
                Manifest.model_validate(manifest)
            except ValidationError as err:
                raise CampaignStateError(f"{manifest_file}: {first_validation_error(err)}") from None
        listed = set(listed_run_folders(campaign, manifest))
    elif started:
        raise CampaignStateError(
            f"{manifest_file}: missing, although {len(started)} run folder(s) were run "
            f"(e.g. {started[0] / STATE_FILE}); restore it from a backup")
    for folder in sorted(folders | listed):
        run_json = folder / RUN_JSON
        if not run_json.exists():
            why = "campaign.json lists this run" if folder in listed else f"the folder has a {STATE_FILE}"
            raise CampaignStateError(f"{run_json}: missing ({why}); restore the run folder")
        _json_object(run_json)
        if harness_schema:
            try:
                load_run_spec(folder)
            except RunFolderError as err:
                raise CampaignStateError(str(err)) from None
        state_file = folder / STATE_FILE
        if state_file.exists():
            state = _json_object(state_file)
            if harness_schema:
                try:
                    RunStateFile.model_validate(state)
                except ValidationError as err:
                    raise CampaignStateError(f"{state_file}: {first_validation_error(err)}") from None
