"""The harness's call into the statistics stage: make a campaign's results.json.

`harness compare` and `harness report` call :func:`ensure_results` before their
stage reads files, so the regression and the report only ever read results.json
and never run the post-processing themselves (data flows one way: postproc ->
results.json -> regression / report).

Fresh results only (issue 21): an existing results.json is reused only when it was
made by this tree's commit, from a tree without uncommitted changes, and after the
last change of every file it is made of (each run's run.json, monitors, timing.json
and state file, and the campaign's campaign.json and calibration.json); otherwise the
post-processing runs again and says why (:func:`staleness`).
"""

from __future__ import annotations

import json
import sys
from collections.abc import Iterator
from pathlib import Path

# The files of a campaign that results.json is computed from (contracts/RESULTS.md).
CAMPAIGN_INPUTS = ("campaign.json", "calibration.json")
RUN_INPUTS = ("run.json", "timing.json", "harness-run.json", "cpu_time.json")


class ResultsError(RuntimeError):
    """results.json is missing and the post-processing could not write it."""


def _inputs(campaign_dir: Path) -> Iterator[Path]:
    for name in CAMPAIGN_INPUTS:
        yield campaign_dir / name
    for run_json in campaign_dir.rglob("run.json"):
        folder = run_json.parent
        for name in RUN_INPUTS:
            yield folder / name
        monitors = folder / "monitors"
        if monitors.is_dir():
            yield from monitors.iterdir()


def staleness(campaign_dir: Path, tree: tuple[str | None, bool | None]) -> str | None:
    """Why the campaign's results.json cannot be reused (None: it can).

    ``tree``: (commit, dirty) of this tree (postproc.provenance.tree_commit).
    """
    results_file = campaign_dir / "results.json"
    try:
        results = json.loads(results_file.read_text())
        made = results["provenance"]
        commit, dirty = made["postprocessed_commit"], made["postprocessed_dirty"]
    except (OSError, ValueError, KeyError, TypeError):
        return "it records no commit that post-processed it (made before results.json recorded one)"
    this_commit, this_dirty = tree
    if this_commit is None:
        return "this tree's commit is unknown (not a git checkout)"
    if commit != this_commit:
        return f"it was post-processed by commit {str(commit)[:10]}, this tree is {this_commit[:10]}"
    if dirty or this_dirty:
        return "the tree has uncommitted changes, so the code that made it may not be this code"
    made_at = results_file.stat().st_mtime_ns
    newer = [p for p in _inputs(campaign_dir) if p.is_file() and p.stat().st_mtime_ns > made_at]
    if newer:
        return (f"{len(newer)} of its input file(s) changed after it was written "
                f"(first: {newer[0].relative_to(campaign_dir)})")
    return None


def ensure_results(campaign_dir: Path) -> Path:
    """The campaign's results.json, post-processed again unless it is fresh (:func:`staleness`)."""
    results_file = campaign_dir / "results.json"
    if not campaign_dir.is_dir():
        return results_file  # the stage that reads it says the campaign folder does not exist
    from postproc.provenance import tree_commit

    if results_file.is_file():
        why = staleness(campaign_dir, tree_commit())
        if why is None:
            return results_file
        if next(campaign_dir.rglob("run.json"), None) is None:
            # a results.json without its run folders (a copied baseline): nothing to make it again from
            print(f"harness: {results_file} is not fresh ({why}) but the folder holds no run folder to "
                  "post-process again: read as it is", file=sys.stderr)
            return results_file
        print(f"harness: post-processing {campaign_dir} again: its results.json is not fresh ({why})",
              file=sys.stderr)
    try:
        # lazy: `harness --help` and the commands that do not post-process stay fast;
        # import the module itself so an environment installed before
        # postproc/__init__.py existed still finds it
        from postproc.campaign_results import campaign_results
    except ImportError as err:
        raise ResultsError(
            f"{results_file} cannot be made: the post-processing (postproc.campaign_results) "
            f"cannot be imported ({err}); run the statistics first"
        ) from err
    campaign_results(campaign_dir)
    if not results_file.is_file():
        raise ResultsError(f"postproc.campaign_results did not write {results_file}")
    return results_file
