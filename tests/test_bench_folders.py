"""The run folders of `harness bench` (contracts/RUN_FOLDER.md, "Who writes it"): every
leg and the settling of its bed run the folder exactly as the one builder wrote it
(nothing edits, adds or removes a file between the builder and the first command),
and the builder's options alone give each solver what it reads. No solver runs."""

from __future__ import annotations

import os

import re
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile

from harness.benchmark import dpmfoam, legs
from harness.benchmark import muller as bed
from harness.run_folder import builder as run_folder_builder
from harness.run_folder.builder import build_run_folder
from harness.verification import verification_case

SIM_TIME = 0.002
GAS_STEPS = 20


class _FirstCommand(Exception):
    """Raised in place of the leg's first solver or mesher command."""


def _snapshot(folder: Path) -> dict[str, bytes | None]:
    return {p.relative_to(folder).as_posix(): p.read_bytes() if p.is_file() else None
            for p in sorted(folder.rglob("*"))}


def _files(folder: Path) -> set[str]:
    return {p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file()}


@pytest.fixture
def watched(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> dict[Path, dict[str, bytes | None]]:
    """Folders as the builder left them; the leg's first command checks its folder is unchanged."""
    built: dict[Path, dict[str, bytes | None]] = {}

    def build(target: Path, options: object) -> Path:
        folder = run_folder_builder.build_run_folder(target, options)  # type: ignore[arg-type]
        assert folder not in built, f"{folder} written twice"
        built[folder] = _snapshot(folder)
        return folder

    def first_command(_cmd: object, folder: Path, *_args: object, **_kw: object) -> None:
        folder = Path(folder)
        assert folder in built, f"{folder} was not written by the builder"
        assert _snapshot(folder) == built[folder], f"{folder} changed after the builder wrote it"
        raise _FirstCommand

    for module in (legs, dpmfoam, bed, verification_case):
        monkeypatch.setattr(module, "build_run_folder", build, raising=False)
    for name in ("_foam", "_run_logged", "run_liggghts"):
        monkeypatch.setattr(legs, name, first_command)
    monkeypatch.setattr(bed, "run_liggghts", first_command)
    monkeypatch.setattr(legs, "solver_path", lambda: Path("cfdDemFoam"))
    monkeypatch.setattr(bed, "CACHE", tmp_path / "cache")
    return built


@pytest.mark.parametrize("np_", [1, 2])
def test_every_bench_leg_runs_the_folder_as_the_builder_wrote_it(
        watched: dict[Path, dict[str, bytes | None]], tmp_path: Path, np_: int) -> None:
    positions = bed.lattice()
    runs = {
        "coupled": lambda: legs.coupled(tmp_path, positions, SIM_TIME, np_),
        "dem_alone": lambda: legs.dem_alone(tmp_path, positions, SIM_TIME, np_),
        "gas_alone": lambda: legs.gas_alone(tmp_path, SIM_TIME, GAS_STEPS, np_),
        "dpmfoam": lambda: legs.dpmfoam(tmp_path, positions, 5e-5, np_),
    }
    for name, run in runs.items():
        with pytest.raises(_FirstCommand):
            run()
        assert tmp_path / f"{name}_np{np_}" in watched
    with pytest.raises(_FirstCommand):
        bed.settled_bed(lambda _msg: None)
    # settled in a folder of this process's own (issue 22): cache/settle_run.<pid>.*/settle_run
    assert any(w.name == "settle_run" and w.parent.parent == tmp_path / "cache"
               and w.parent.name.startswith(f"settle_run.{os.getpid()}.") for w in watched), watched


def _foam(path: Path) -> ParsedParameterFile:
    return ParsedParameterFile(str(path))


def test_gas_alone_folder_is_pimplefoams(tmp_path: Path) -> None:
    folder = build_run_folder(tmp_path / "gas", legs.gas_alone_options(SIM_TIME, GAS_STEPS, 2))
    assert _files(folder) == {
        "system/blockMeshDict", "system/controlDict", "system/decomposeParDict", "system/fvSchemes",
        "system/fvSolution", "constant/g", "constant/transportProperties", "constant/turbulenceProperties",
        "0/U", "0/p"}
    control = _foam(folder / "system/controlDict")
    assert control["application"] == "pimpleFoam" and control["adjustTimeStep"] == "no"
    assert control["deltaT"] == pytest.approx(SIM_TIME / GAS_STEPS, rel=1e-12)
    transport = _foam(folder / "constant/transportProperties")
    assert dict(transport.content) == {"transportModel": "Newtonian",
                                       "nu": pytest.approx(bed.MU_GAS / bed.RHO_GAS, rel=1e-9)}
    assert _foam(folder / "constant/turbulenceProperties")["simulationType"] == "laminar"
    assert str(_foam(folder / "0/p")["dimensions"]) == str(_foam(folder / "0/U")["dimensions"]).replace(
        "1 -1", "2 -2")  # m2/s2 against the velocity's m/s
    assert _foam(folder / "system/decomposeParDict")["numberOfSubdomains"] == 2


def test_dpmfoam_folder_is_dpmfoams(tmp_path: Path) -> None:
    positions = bed.lattice()[:50]
    folder = build_run_folder(tmp_path / "dpm", dpmfoam.dpmfoam_options(positions, 5e-5, (1, 1, 1)))
    assert _files(folder) == {
        "system/blockMeshDict", "system/controlDict", "system/decomposeParDict", "system/fvSchemes",
        "system/fvSolution", "constant/g", "constant/transportProperties", "constant/turbulenceProperties.air",
        "constant/kinematicCloudProperties", "constant/kinematicCloudPositions", "0/U.air", "0/p"}
    control = _foam(folder / "system/controlDict")
    assert control["application"] == "DPMFoam"
    assert control["deltaT"] == pytest.approx(bed.TAU_COLL / 32, rel=1e-12)
    assert control["maxDeltaT"] == pytest.approx(dpmfoam.DPM_MAX_DELTA_T, rel=1e-12)
    assert _foam(folder / "constant/transportProperties")["nu"] == pytest.approx(bed.MU_GAS / bed.RHO_GAS, rel=1e-9)
    cloud = (folder / "constant/kinematicCloudProperties").read_text()
    contact = dpmfoam.contact_coefficients()
    youngs = [float(v) for v in re.findall(r"youngsModulus (\S+);", cloud)]
    assert youngs == pytest.approx([contact["youngsModulus"], contact["wallYoungsModulus"]], rel=1e-9)
    assert float(re.search(r" alpha (\S+);", cloud).group(1)) == pytest.approx(contact["alpha"], rel=1e-9)  # type: ignore[union-attr]
    rows = re.findall(r"^\((\S+) (\S+) (\S+)\)$", (folder / "constant/kinematicCloudPositions").read_text(), re.M)
    assert np.array(rows, dtype=float) == pytest.approx(positions, rel=1e-9)
    assert "interstitialInletVelocity; inletVelocity uniform (0 0.6 0)" in (folder / "0/U.air").read_text()
    assert "pRefCell 0" in (folder / "system/fvSolution").read_text()


def test_dem_alone_and_settle_scripts_are_in_liggghts_with_the_grid_and_the_run(tmp_path: Path) -> None:
    folder = build_run_folder(tmp_path / "dem", legs.dem_alone_options(bed.lattice(), SIM_TIME, 2))
    px, py, pz = legs.grid(2)
    head = (f"variable px index {px}\nvariable py index {py}\nvariable pz index {pz}\n"
            "variable restart index none\nvariable restarted index 0\n")
    run = f"thermo 1000\nrun {round(SIM_TIME / (bed.TAU_COLL / 32))}\n"
    assert (folder / "in.dem_alone").read_text() == head + (folder / "in.liggghts").read_text() + run
    settle = build_run_folder(tmp_path / "settle", bed.settle_options())
    text = (settle / "in.settle").read_text()
    assert text.startswith("variable px index 1\n") and f"run {round(bed.SETTLE_TIME / (bed.TAU_COLL / 32))}\n" in text
    assert text.endswith('format "%d %.12g %.12g %.12g %.6g %.6g %.6g"\n')


def test_options_refuse_a_folder_its_solver_cannot_run() -> None:
    options = verification_case.run_folder_options(bed.bench_case(bed.lattice()[:4], SIM_TIME), "x")
    with pytest.raises(ValueError, match="DEM part"):
        replace(options, dem=None)
    with pytest.raises(ValueError, match="DPMFoam"):
        replace(options, solver="DPMFoam", dem=None, manifest=None)
    with pytest.raises(ValueError, match="not one of"):
        replace(options, solver="icoFoam")
