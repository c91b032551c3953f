"""Regression of a campaign against a committed baseline (what `harness compare` does).

Where it sits in the one-way flow (README "Repository layout"):

    monitor files -> postproc -> results.json -> regression -> comparison.json -> report

It reads two results.json files (contracts/RESULTS.md) and writes comparison.json,
and imports nothing from report or from the rest of harness, and of postproc only its
pure statistics of batch means (postproc.mean_difference, postproc.batch_trend; a test
checks this, tests/test_layering.py). It cannot live in report/: the report only
reads comparison.json, and a comparison is a gate of the pipeline (the exit status of
`make nightly`), not a page of the document. It does not belong in postproc/ either:
postproc turns one campaign's monitor files into numbers, while a regression judges
two campaigns' numbers. It is in harness/ because harness orchestrates the stages and
owns the verdicts that decide what the pipeline does next; being self-contained, it
could become a top-level package without a change.

- :mod:`harness.regression.comparison`: the pure functions (which test judges each
  quantity, tolerances, calibrated performance), tested on synthetic campaigns without
  running anything.
- :mod:`harness.regression.batch_test`: Welch on the batch means after the inlet ramp,
  Holm over the campaign, the trend check, the minimum detectable difference.
- :mod:`harness.regression.baseline`: finding the baseline, the printed table and
  writing comparison.json.
"""
