#!/bin/bash
# The campaign -> compare -> report pipeline behind `make report`, `make nightly`
# and `make release` (one place, so the three targets cannot drift apart).
#   report/campaign.sh TIER SCHEDULER VERDICT
# SCHEDULER: local (harness run) or slurm (harness submit, then wait for the jobs).
# VERDICT: "exit" makes the exit status the regression verdict (0 pass, 1 fail,
# 2 no baseline); "exit-if-baseline" the same but 0 when the tier has no baseline;
# "print" only prints it (exit 0 once the report is written).
set -uo pipefail
tier="$1"; scheduler="$2"; verdict_mode="$3"
here="$(cd "$(dirname "$0")/.." && pwd)"
cd "$here"
harness=".venv/bin/harness"
python=".venv/bin/python"
campaign="campaigns/$tier"
baseline="cases/baselines/$tier/results.json"
if [ "$tier" = nightly ]; then
    # One folder per night and commit, kept: <root>/<YYYY-MM-DD>-<commit> (a rerun the
    # same night on the same commit resumes it); history.jsonl beside them.
    nightly_root="${NIGHTLY_ROOT:-campaigns/nightly}"
    campaign="$nightly_root/$(date -u +%F)-$(git rev-parse --short=10 HEAD 2>/dev/null || echo unknown)"
fi

echo "== $tier campaign ($scheduler) in $campaign"
if [ "$scheduler" = slurm ]; then
    "$harness" submit --scheduler slurm --tier "$tier" --campaign "$campaign" \
        && "$python" -m harness.execution.wait "$campaign"
    run_status=$?
elif [ "$scheduler" = local ]; then
    "$harness" run --tier "$tier" --campaign "$campaign"
    run_status=$?
else
    echo "unknown SCHEDULER=$scheduler (local or slurm)" >&2; exit 2
fi
[ $run_status -eq 0 ] || echo "== some runs did not finish (status $run_status); the report shows which" >&2

# The physics verification goes into the report (VERIFY=0 skips it, e.g. when the
# campaign ran elsewhere and only the report is wanted).
if [ "${VERIFY:-1}" != 0 ]; then
    echo "== harness verify -> $campaign/verification.json"
    "$harness" verify --json "$campaign/verification.json" \
        || echo "== some verification checks failed; the report shows which" >&2
fi

verdict=2
rm -f "$campaign/comparison.json"  # never show a comparison of an earlier state
if [ -f "$baseline" ]; then
    echo "== harness compare against $baseline"
    "$harness" compare --campaign "$campaign"
    verdict=$?
else
    echo "== no baseline $baseline: no regression comparison"
fi

if [ "$tier" = nightly ]; then
    # Tonight goes into the history before the report, so the report's trend plots
    # (regression chapter, last 30 nights of history.jsonl) end with this night.
    # (postproc's status 1 only says some run could not be post-processed: the night
    # is recorded all the same, and the report lists those runs.)
    "$python" -m postproc "$campaign"
    "$python" -m harness.pipeline.history "$campaign" --verdict-status "$verdict" \
        || echo "== the night could not be added to the history" >&2
fi

echo "== harness report"
"$harness" report --campaign "$campaign" || { echo "== the report could not be written" >&2; exit 2; }
echo "== report: $here/report/out/$(basename "$campaign")/index.html (and report.pdf)"
case $verdict in
    0) echo "== regression verdict: PASS" ;;
    1) echo "== regression verdict: FAIL (see the report's regression chapter)" ;;
    *) echo "== regression verdict: none (no baseline or bad input)" ;;
esac
if [ "$verdict_mode" = exit ]; then exit $verdict; fi
if [ "$verdict_mode" = exit-if-baseline ] && [ -f "$baseline" ]; then exit $verdict; fi
exit 0
