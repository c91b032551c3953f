"""The contracts between the stages: the files one stage writes and the next reads.

The bottom layer: harness, postproc and report import it; it imports none of them
(tests/test_layering.py). Each file format has its document here and, where code shares
it, one module:

- run folder (harness writes it, the coupled solver and postproc read it):
  RUN_FOLDER.md; run.json through run_manifest (RunManifest), the monitor types and
  their CSV columns in monitor_types;
- results.json (postproc writes it, report and the regression read it): RESULTS.md;
  file name, schema version and strict-JSON writer in results.

ARCHITECTURE.md has the map of stages and contracts.
"""
