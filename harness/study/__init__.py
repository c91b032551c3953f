"""Parameter studies: a study file (cases/<case>/studies/<name>.yaml) -> one ordinary campaign.

study_file (pydantic models of the file, one-line refusals), overrides (dotted paths into
a case spec's mapping, applied to a copy), plan (the base and each variant as an ordinary
validated spec and its resolved runs, priced by the cost model), generate (their run
folders through the one run-folder writer, the study recorded in campaign.json and in
each run.json). The statistics of a study are postproc/study_results.py's.
ARCHITECTURE.md, "Where to add: a study", has the map.
"""
