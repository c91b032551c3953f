"""Validation report: results.json + campaign manifest + spec files -> HTML and PDF.

Entry points: :func:`report.build.build_report` (what ``harness report`` calls) and
:func:`report.regression.compare_campaign` (what ``harness compare`` calls).
"""
