"""Post-processing: monitor time series -> statistics (NOBM, replicates), derived quantities, metrics.

Entry points: postproc.run_results.run_results(run_dir) and
postproc.campaign_results.campaign_results(campaign_dir) (or `python -m postproc`);
each writes a results.json as documented in postproc/RESULTS.md. The package itself
imports nothing, so that harness reads `postproc.monitor_types` (the monitor names it
validates specs with) without loading the statistics stack.
"""
