"""Post-processing: monitor time series -> statistics (NOBM, replicates), derived quantities, metrics.

Entry points: run_results(run_dir) and campaign_results(campaign_dir); each writes a
results.json as documented in postproc/RESULTS.md.
"""

from postproc.campaign_results import campaign_results
from postproc.run_results import run_results

__all__ = ["campaign_results", "run_results"]
