"""The harness's call into the statistics stage: make a campaign's results.json.

`harness compare` and `harness report` call :func:`ensure_results` before their
stage reads files, so the regression and the report only ever read results.json
and never run the post-processing themselves (data flows one way: postproc ->
results.json -> regression / report).
"""

from __future__ import annotations

from pathlib import Path


class ResultsError(RuntimeError):
    """results.json is missing and the post-processing could not write it."""


def ensure_results(campaign_dir: Path) -> Path:
    """The campaign's results.json; runs the post-processing first when it is absent."""
    results_file = campaign_dir / "results.json"
    if results_file.is_file():
        return results_file
    if not campaign_dir.is_dir():
        return results_file  # the stage that reads it says the campaign folder does not exist
    try:
        # lazy: `harness --help` and the commands that do not post-process stay fast;
        # import the module itself so an environment installed before
        # postproc/__init__.py existed still finds it
        from postproc.campaign_results import campaign_results
    except ImportError as err:
        raise ResultsError(
            f"{results_file} does not exist and the post-processing (postproc.campaign_results) "
            f"cannot be imported ({err}); run the statistics first"
        ) from err
    campaign_results(campaign_dir)
    if not results_file.is_file():
        raise ResultsError(f"postproc.campaign_results did not write {results_file}")
    return results_file
