"""The coupled solver's monitor types (coupling/README.md "Library classes",
contracts/RUN_FOLDER.md "Monitor CSVs"): the one list that the spec validation
(harness.spec.case_spec), the run-folder writer (harness.spec.derived) and the post-processing
dispatch (postproc.run_results.BUILDERS) read. Part of the run-folder contract
(contracts/: imports nothing), so harness reads it without loading the statistics stage.
"""

from __future__ import annotations

# A row of equal boxes tiling the bed's width at one elevation (needs elevation,
# box_width, box_height); its CSV has one column group per box.
BOX_ROW_MONITORS: tuple[str, ...] = ("gasVolumeFraction", "particleVelocity")
# Per particle type over the whole bed (mean height of each type).
TYPE_MONITORS: tuple[str, ...] = ("particleTypeHeight",)
# The mean of a per-particle field over the whole bed (needs field).
FIELD_MONITORS: tuple[str, ...] = ("particleScalarMean",)
MONITOR_TYPES: tuple[str, ...] = BOX_ROW_MONITORS + TYPE_MONITORS + FIELD_MONITORS
