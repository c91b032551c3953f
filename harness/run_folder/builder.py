"""The one run-folder builder (contracts/RUN_FOLDER.md): explicit options
(harness/run_folder/options.py) -> system/, constant/, 0/, in.liggghts,
particles.data and run.json.

``harness generate``, the verification checks, the bench (its coupled, DEM-alone,
gas-alone and DPMFoam legs and the settling of its bed) and the solver test fixture
all write their folders here. A folder is written whole in a hidden
temporary sibling and renamed into place, replacing an older one: a failure never
leaves a half-written folder, no left-over time folder makes the solver resume,
and nothing is patched afterwards.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

from contracts.names import check_name
from contracts.run_manifest import write_run_manifest
from harness.run_folder.foamcase import write_foam_case
from harness.run_folder.liggghts_input import dem_alone_script, liggghts_script
from harness.run_folder.options import RunFolderOptions
from harness.spec.seeding import write_particles_data


def write_contents(folder: Path, options: RunFolderOptions) -> None:
    """Every file of the run folder into an existing empty folder."""
    write_foam_case(folder, options)
    dem = options.dem
    if dem is not None:
        (folder / "in.liggghts").write_text(liggghts_script(options, dem))
        for script in dem.alone_scripts:
            (folder / f"in.{script.name}").write_text(dem_alone_script(options, dem, script))
        write_particles_data(folder / "particles.data", dem.bed, options.mesh.lengths, dem.n_types + 1)
        (folder / "monitors").mkdir()
        (folder / "dem").mkdir()
    if options.manifest is not None:
        write_run_manifest(folder, options.manifest)


def build_run_folder(target: Path, options: RunFolderOptions) -> Path:
    """Write the run folder ``target`` (replacing an old one); returns it."""
    # "<x>/.." would rename the parent away (issue 22): the folder is a name in its parent
    check_name("run folder name", os.fspath(target).rstrip("/").rsplit("/", 1)[-1])
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent))
    try:
        write_contents(tmp, options)
        if target.exists():
            old = target.with_name(f".{target.name}.old")
            if old.exists():
                shutil.rmtree(old)
            target.rename(old)
            tmp.rename(target)
            shutil.rmtree(old)
        else:
            tmp.rename(target)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return target
