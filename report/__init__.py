"""Validation report: results.json + campaign manifest + spec files -> HTML and PDF.

Entry point: :func:`report.build.build_report` (what ``harness report`` calls, after it
has made results.json). The report reads files only: it never runs the post-processing
(postproc) or the regression (harness/regression, whose comparison.json it shows).
"""
