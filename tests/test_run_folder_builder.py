"""The one run-folder builder and the one run.json model (contracts/RUN_FOLDER.md,
"Who writes it" and "run.json"): what a writer asks for is in the written files,
without patching, and run.json goes through one schema."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile

from contracts.run_manifest import RunManifest, parse_run_manifest, read_run_manifest
from harness.run_folder.generate import initial_bed, tier_runs, write_run_folder
from harness.verification import thermal
from harness.verification.verification_case import write_run_folder as write_verification_folder


def _foam(path: Path) -> ParsedParameterFile:
    return ParsedParameterFile(str(path))


def test_generated_run_json_is_the_model_byte_for_byte(tmp_path: Path) -> None:
    # every key harness generate writes is a field of the model, in the file's order
    (spec_file, run), *_ = tier_runs("smoke", "muller")
    folder = write_run_folder(tmp_path / run.case / run.run_id, run, spec_file, 2, initial_bed(run))
    text = (folder / "run.json").read_text()
    manifest = read_run_manifest(folder)
    assert manifest.to_json() == text
    assert manifest.decomposition == [2, 1, 1] and manifest.commands is not None
    assert manifest.commands.solve == [["mpirun", "-np", "2", "cfdDemFoam", "-parallel"]]


def test_unknown_run_json_key_is_an_error_naming_the_file(tmp_path: Path) -> None:
    text = json.dumps({"case": "muller", "run_id": "U0.6", "end_tiem": 1.0})
    with pytest.raises(ValueError, match=r"x/run.json: invalid run manifest: .*end_tiem"):
        parse_run_manifest(text, "x/run.json")
    assert RunManifest.model_validate({"case": "muller", "run_id": "U0.6"}).comparable_with_experiment is False


def test_thermal_options_are_in_the_files_as_written(tmp_path: Path) -> None:
    """The closed adiabatic box of the energy check: cfdDemRhoFoam everywhere, tight
    Krylov solver, no flow through inlet or outlet, adiabatic walls."""
    case, setup = thermal.energy_case()
    folder = thermal.write_thermal_folder(tmp_path / "energy", case, setup, "energy")
    assert _foam(folder / "system/controlDict")["application"] == "cfdDemRhoFoam"
    manifest = read_run_manifest(folder)
    assert manifest.solver == "cfdDemRhoFoam" and manifest.commands is not None
    assert manifest.commands.solve[-1][-1 if case.n_ranks == 1 else -2] == "cfdDemRhoFoam"
    solvers = _foam(folder / "system/fvSolution")["solvers"]
    for name in ("U", "h", "Yi"):  # PyFoam looks the regex key up as OpenFOAM does
        assert solvers[name]["solver"] == "PBiCGStab" and solvers[name]["tolerance"] == pytest.approx(1e-14)
    assert _foam(folder / "0/U")["boundaryField"]["outlet"]["type"] == "noSlip"
    assert _foam(folder / "0/p")["boundaryField"]["outlet"]["type"] == "fixedFluxPressure"
    assert {p["type"] for p in _foam(folder / "0/T")["boundaryField"].values()} == {"zeroGradient"}
    coupling = _foam(folder / "constant/couplingProperties")
    assert coupling["thermalLogInterval"] == 0 and coupling["conservationLog"] == "no"
    assert _foam(folder / "constant/transportProperties")["thermal"]["heatTransferModel"] == "Gunn"
    assert "fix temperature all property/atom temperature" in (folder / "in.liggghts").read_text()


def test_rewriting_a_folder_leaves_nothing_of_the_old_one(tmp_path: Path) -> None:
    # a left-over time folder would make the solver resume (startFrom latestTime)
    case, setup, _ = thermal.lumped_case()
    folder = write_verification_folder(tmp_path / "lumped", case, "lumped")
    (folder / "0.05").mkdir()
    write_verification_folder(folder, case, "lumped")
    assert not (folder / "0.05").exists()
    assert "# frozen bed" in (folder / "in.liggghts").read_text()
    assert _foam(folder / "0/U")["boundaryField"]["walls"]["type"] == "slip"
