"""Post-processing: monitor time series -> statistics (NOBM, replicates), derived quantities, metrics.

Entry points: postproc.run_results.run_results(run_dir) and
postproc.campaign_results.campaign_results(campaign_dir) (or `python -m postproc`);
each writes a results.json as documented in contracts/RESULTS.md (its schema version
and strict-JSON writer: contracts.results). It reads run folders through
contracts.run_manifest and imports nothing of harness or report (tests/test_layering.py).
"""
