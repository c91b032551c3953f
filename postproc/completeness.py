"""Whether a run's statistics cover the run the protocol asked for: complete or partial.

A run that failed, or stopped before its end time, has fewer batches than its
averaging protocol: its CIs are wider and a regression against a complete baseline
passes more easily (issue 21). Such a run is *partial*, and the readers of
results.json (``harness compare``, the pipeline, the report) say so and fail the night
instead of judging its quantities as if they were a whole run. The rules, each a
reason in ``completeness.reasons`` (contracts/RESULTS.md, "completeness"):

* its state in campaign.json is not ``finished`` (failed, still running, pending);
* a monitor's last sample is more than ``END_TIME_SLACK`` sample intervals before
  run.json's ``end_time`` (a complete monitor samples up to the end time: its last
  sample is at most one interval before it);
* a monitor was left out of the statistics (file missing or corrupt: ``excluded_monitors``).

Pure functions of the per-run results dict and its campaign.json entry.
"""

from __future__ import annotations

import math
from typing import Any

# A complete monitor's last sample lies within one sample interval of the end time;
# half an interval more absorbs sample times written at the first gas step after each
# interval (the solver's steps need not divide the interval).
END_TIME_SLACK = 1.5
_TIME_EPS = 1e-9


def batches_covered(last_time: float, interval: float | None, averaging: dict[str, Any] | None,
                    end_time: float | None) -> tuple[int, int] | None:
    """(batches whose samples all lie before ``last_time``, batches of the protocol), or
    None without an averaging protocol. A batch [a, a + L) is covered when its last
    sample, at a + L - interval, was written."""
    if not averaging or not averaging.get("batch_length"):
        return None
    discard, length = float(averaging.get("discard") or 0.0), float(averaging["batch_length"])
    n = averaging.get("n_batches")
    if n is None:
        if end_time is None:
            return None
        n = max(int(math.floor((end_time - discard) / length + _TIME_EPS)), 1)
    covered = math.floor((last_time + (interval or 0.0) - discard) / length + 1e-6)
    return max(0, min(int(n), covered)), int(n)


def run_completeness(result: dict[str, Any], state_entry: dict[str, Any] | None = None) -> dict[str, Any]:
    """The ``completeness`` block of one run of a campaign results.json."""
    reasons: list[str] = []
    entry = state_entry or {}
    state = result.get("state") or entry.get("state")
    if state is not None and state != "finished":
        text = f"state {state}"
        if isinstance(entry.get("exit_status"), int):
            text += f", exit status {entry['exit_status']}"
        if entry.get("failure"):
            text += f": {entry['failure']}"
        reasons.append(text)
    end_time = result.get("end_time")
    coverage = list(result.get("monitor_coverage") or [])
    short = [c for c in coverage if isinstance(end_time, (int, float))
             and c["last_sample_time"] < end_time - END_TIME_SLACK * (c.get("interval") or 0.0) - _TIME_EPS]
    last = min((c["last_sample_time"] for c in short), default=None)
    if last is not None:
        first = min(short, key=lambda c: c["last_sample_time"])
        text = f"monitors end at t = {last:g} s, before the end time {end_time:g} s"
        batches = batches_covered(last, first.get("interval"), result.get("averaging"), end_time)
        if batches is not None:
            text += f" ({batches[0]} of {batches[1]} averaging batches)"
        reasons.append(text)
    excluded = list(result.get("excluded_monitors") or [])
    if excluded:
        reasons.append(f"monitor(s) {', '.join(excluded)} left out of the statistics (see its problems)")
    return {"complete": not reasons, "reasons": reasons, "end_time": end_time, "last_sample_time": last}


def campaign_completeness(runs: list[dict[str, Any]], failures: list[dict[str, Any]]) -> dict[str, Any]:
    """The campaign's ``completeness`` block: the partial runs and the run folders that
    could not be post-processed at all."""
    partial = [{"case": r.get("case"), "run_id": r.get("run_id"), "reasons": r["completeness"]["reasons"]}
               for r in runs if not (r.get("completeness") or {}).get("complete", True)]
    unprocessed = [str(f.get("run_dir")) for f in failures]
    return {"complete": not partial and not unprocessed, "n_runs": len(runs), "partial_runs": partial,
            "unprocessed_run_folders": unprocessed}
