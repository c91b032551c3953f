"""Run folders: what `harness generate` writes and the coupled solver reads (contracts/RUN_FOLDER.md).

generate (specs -> the builder's options, one folder per run of a tier), options (what
goes into a run folder, said explicitly), builder (the one writer: a folder whole, in a
temporary sibling renamed into place), and the files it writes: foamcase (system/,
constant/, 0/ with PyFoam), liggghts_input (in.liggghts), dpmfoam_files (the bench's
DPMFoam leg). run.json itself is contracts.run_manifest.
"""
