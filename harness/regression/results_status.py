"""Fresh and complete: whether a campaign's results.json is this tree's, and whole.

Read from the ``completeness`` and ``provenance`` blocks that the post-processing
writes into a campaign results.json (postproc/completeness.py, postproc/provenance.py,
contracts/RESULTS.md). Two ways a comparison can be made on results that do not say
what they seem to:

* *partial*: a run failed or stopped before its end time (fewer batches than the
  protocol, wider CIs, a regression that passes more easily), a monitor was left out,
  or a run folder could not be post-processed at all;
* *stale*: the campaign was run by another commit than the tree that judges it (a
  ``campaigns/<tier>`` folder reused after a code change: its finished runs are not
  rerun), so its numbers are that commit's, not this tree's.

Either fails the night (harness/pipeline/driver.py); ``harness compare`` and the report
say which, with the commits. A pure function of the results dict.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any


@dataclass(frozen=True)
class ResultsStatus:
    n_runs: int
    partial: list[str] = field(default_factory=list)  # "case/run: reason; reason"
    unprocessed: list[str] = field(default_factory=list)  # run folders without results
    campaign_commit: str | None = None
    tree_commit: str | None = None
    same_commit: bool | None = None
    dirty: bool = False  # either tree had uncommitted changes
    not_recorded: bool = False  # results.json without completeness/provenance (made before they existed)

    @property
    def stale(self) -> bool:
        return self.same_commit is False

    @property
    def passed(self) -> bool:
        return not (self.partial or self.unprocessed or self.stale or self.not_recorded)

    def made_by(self) -> str:
        """'made by commit X (this tree is Y)', the line that keeps a reused campaign from passing silently."""
        made = (self.campaign_commit or "an unrecorded commit")[:10]
        tree = (self.tree_commit or "unknown")[:10]
        return f"campaign made by commit {made} (this tree is {tree})"

    def lines(self) -> list[str]:
        """One line per finding (a passing status: one line saying so)."""
        out: list[str] = []
        if self.not_recorded:
            out.append("results.json records no completeness or provenance (made before they were recorded): "
                       "post-process the campaign again")
        if self.stale:
            out.append(f"stale: {self.made_by()}: its runs were not rerun for this tree")
        if self.partial:
            out.append(f"partial: {len(self.partial)} of {self.n_runs} runs: " + " | ".join(self.partial))
        if self.unprocessed:
            out.append(f"partial: {len(self.unprocessed)} run folder(s) could not be post-processed: "
                       + ", ".join(self.unprocessed))
        if not out:
            made = "" if self.campaign_commit is None else f", made by commit {self.campaign_commit[:10]}"
            out.append(f"fresh and complete: {self.n_runs} runs{made}"
                       + (" (a tree with uncommitted changes)" if self.dirty else ""))
        return out

    def to_json(self) -> dict[str, Any]:
        return {"passed": self.passed, "stale": self.stale, "partial_runs": self.partial,
                "unprocessed_run_folders": self.unprocessed, "campaign_commit": self.campaign_commit,
                "tree_commit": self.tree_commit, "same_commit": self.same_commit, "lines": self.lines()}


def results_status(results: dict[str, Any]) -> ResultsStatus:
    """The status of a campaign results.json (``completeness`` and ``provenance`` blocks)."""
    completeness = results.get("completeness")
    made = results.get("provenance")
    runs = results.get("runs") or []
    if not isinstance(completeness, dict) or not isinstance(made, dict):
        return ResultsStatus(n_runs=len(runs), not_recorded=True)
    partial = [f"{p.get('case')}/{p.get('run_id')}: {'; '.join(p.get('reasons') or [])}"
               for p in completeness.get("partial_runs") or []]
    return ResultsStatus(
        n_runs=len(runs), partial=partial,
        unprocessed=[str(f) for f in completeness.get("unprocessed_run_folders") or []],
        campaign_commit=made.get("campaign_commit"), tree_commit=made.get("postprocessed_commit"),
        same_commit=made.get("same_commit"),
        dirty=bool(made.get("campaign_dirty") or made.get("postprocessed_dirty")),
    )
