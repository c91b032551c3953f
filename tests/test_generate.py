"""`harness generate` / `harness cases`: run folders per harness/RUN_FOLDER.md, seeding,
bad input, and (integration) blockMesh + checkMesh and a LIGGGHTS dry run of every
smoke run folder."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from harness.foam import foam_environment
from harness.generate import generate_campaign
from harness.seeding import min_gap, random_bed
from harness.specs import CASES_DIR, CASE_NAMES

REQUIRED = ["run.json", "in.liggghts", "particles.data", "system/blockMeshDict", "system/controlDict",
            "system/fvSchemes", "system/fvSolution", "system/decomposeParDict", "constant/g",
            "constant/transportProperties", "constant/couplingProperties", "0/U", "0/p"]


def _harness(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "harness", *args], capture_output=True, text=True, env=env)


@pytest.fixture(scope="module")
def smoke(tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    out = tmp_path_factory.mktemp("campaign") / "smoke"
    return generate_campaign("smoke", out)


def test_cases_json_lists_tiers() -> None:
    release = json.loads(_harness("cases", "--tier", "release", "--json").stdout)
    assert len(release) == 23
    assert {r["case"] for r in release} == set(CASE_NAMES)
    for row in release:
        assert set(row) >= {"case", "run_id", "conditions", "particles", "end_time", "estimated_cost_s"}
        assert row["particles"] > 0 and row["estimated_cost_s"] > 0
    for tier in ("smoke", "nightly"):
        rows = json.loads(_harness("cases", "--tier", tier, "--json").stdout)
        assert len(rows) == 15 and len({(r["case"], r["run_id"]) for r in rows}) == 15
    text = _harness("cases", "--tier", "smoke").stdout
    assert "muller" in text and "U0.6" in text and "15 runs" in text


def test_smoke_run_folders_follow_the_contract(smoke: list[Path]) -> None:
    assert len(smoke) == 15
    for folder in smoke:
        for rel in REQUIRED:
            assert (folder / rel).is_file(), f"{folder}: missing {rel}"
        run = json.loads((folder / "run.json").read_text())
        assert run["case"] == folder.parent.name and run["run_id"] == folder.name
        assert run["spec_hash"].startswith("sha256:") and run["tier"] == "smoke"
        assert run["solver"] == ("cfdDemRhoFoam" if run["case"] in ("patil", "li_janssen") else "cfdDemFoam")
        assert run["commands"]["solve"] == [[run["solver"]]]
        assert sum(t["count"] for t in run["particle_types"]) == run["n_particles"]
        for m in run["monitors"]:
            assert m["file"] in run["expected_outputs"]
        head = (folder / "particles.data").read_text().splitlines()[:4]
        assert f"{run['n_particles']} atoms" in head
        assert f"{len(run['particle_types']) + 1} atom types" in head
    # no temporary or stale siblings left behind
    assert not [p for p in smoke[0].parent.parent.rglob(".*") if p.is_dir()]


def test_regenerating_replaces_folders_atomically(tmp_path: Path) -> None:
    first = generate_campaign("smoke", tmp_path, case="link")
    (first[0] / "stale").write_text("old")
    again = generate_campaign("smoke", tmp_path, case="link")
    assert again == first and not (again[0] / "stale").exists()
    assert sorted(p.name for p in (tmp_path / "link").iterdir()) == ["B1", "B2", "B3"]


def test_parallel_decomposition(tmp_path: Path) -> None:
    (folder,) = generate_campaign("smoke", tmp_path, case="muller", np=2)[:1]
    run = json.loads((folder / "run.json").read_text())
    assert run["commands"]["solve"] == [["mpirun", "-np", "2", "cfdDemFoam", "-parallel"]]
    assert run["decomposition"] == [2, 1, 1]
    assert "numberOfSubdomains 2" in (folder / "system/decomposeParDict").read_text()


def test_random_bed_is_reproducible_without_overlap_large_first() -> None:
    box = (0.05, 0.1, 0.015)
    a = random_bed(box, [600, 400], [1.51e-3, 2.49e-3], [2525.0, 2525.0], seed=3)
    b = random_bed(box, [600, 400], [1.51e-3, 2.49e-3], [2525.0, 2525.0], seed=3)
    c = random_bed(box, [600, 400], [1.51e-3, 2.49e-3], [2525.0, 2525.0], seed=4)
    assert np.array_equal(a.positions, b.positions)
    assert not np.array_equal(a.positions, c.positions)
    assert min_gap(a) >= 0.0
    assert (a.types[:400] == 2).all() and (a.types[400:] == 1).all()  # large first
    r = a.diameters[:, None] / 2
    assert (a.positions - r >= 0).all() and (a.positions + r <= np.array(box)).all()


def test_smoke_beds_fit_and_do_not_overlap(smoke: list[Path]) -> None:
    from harness.seeding import Bed

    for folder in smoke:
        rows = (folder / "particles.data").read_text().split("Atoms\n\n", 1)[1].split()
        a = np.array(rows, dtype=float).reshape(-1, 7)
        bed = Bed(a[:, 4:7], a[:, 2], a[:, 3], a[:, 1].astype(int))
        assert min_gap(bed) >= -1e-12, folder
        run = json.loads((folder / "run.json").read_text())
        assert bed.count == run["n_particles"]


# --- bad input through the command line -------------------------------------------------


def _mutated_cases(tmp_path: Path, case: str, path: list[object], value: object) -> Path:
    cases = tmp_path / "cases"
    for name in CASE_NAMES:
        (cases / name).mkdir(parents=True)
        shutil.copy(CASES_DIR / name / "spec.yaml", cases / name / "spec.yaml")
    spec_file = cases / case / "spec.yaml"
    data = yaml.safe_load(spec_file.read_text())
    node = data
    for k in path[:-1]:
        node = node[k]  # type: ignore[index]
    if value is None:
        del node[path[-1]]  # type: ignore[arg-type]
    else:
        node[path[-1]] = value  # type: ignore[index]
    spec_file.write_text(yaml.safe_dump(data, allow_unicode=True))
    return cases


@pytest.mark.parametrize("case,path,value,key", [
    ("link", ["gas", "colour"], "blue", "gas.colour"),                                # unknown key
    ("patil", ["geometry", "Lx"], None, "geometry.Lx"),                               # missing value
    ("muller", ["particles", 0, "diameter"], "1.2 kg", "particles[0].diameter"),      # wrong unit
    ("goldschmidt", ["particles", 1, "diameter"], "-2.49 mm", "particles[1].diameter"),  # negative
    ("li_janssen", ["contact", "pairs", 0, "restitution"], 1.5, "contact.pairs[0].restitution"),
    ("link", ["monitors", 1, "elevation"], "2 m", "monitors[1]"),                     # outside
    ("patil", ["initial_bed", "height"], "400 mm", "initial_bed.height"),             # bed too tall
])
def test_generate_rejects_bad_spec_before_writing(tmp_path: Path, case: str, path: list[object],
                                                   value: object, key: str) -> None:
    cases = _mutated_cases(tmp_path, case, path, value)
    out = tmp_path / "out"
    env = {**__import__("os").environ, "HARNESS_CASES_DIR": str(cases)}
    proc = _harness("generate", "--tier", "smoke", "--out", str(out), env=env)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert str(cases / case / "spec.yaml") in lines[0] and f": {key}: " in lines[0]
    assert not out.exists()


# --- integration: the real OpenFOAM and LIGGGHTS accept every smoke run folder ---------------


@pytest.mark.integration
def test_smoke_meshes_pass_checkmesh(smoke: list[Path]) -> None:
    env = foam_environment()
    for folder in smoke:
        for cmd in (["blockMesh"], ["checkMesh"]):
            proc = subprocess.run(cmd, cwd=folder, env=env, capture_output=True, text=True, timeout=300)
            (folder / f"log.{cmd[0]}").write_text(proc.stdout + proc.stderr)
            assert proc.returncode == 0, f"{folder}: {cmd[0]} failed\n{(proc.stdout + proc.stderr)[-2000:]}"
        assert "Mesh OK." in proc.stdout, f"{folder}: checkMesh\n{proc.stdout[-2000:]}"
        run = json.loads((folder / "run.json").read_text())
        cells = int(re.search(r"cells:\s+(\d+)", proc.stdout).group(1))  # type: ignore[union-attr]
        assert cells == run["n_cells"]
        patches = set(re.findall(r"^\s+(inlet|jet|outlet|walls)\s+\d+", proc.stdout, re.M))
        assert patches == ({"inlet", "jet", "outlet", "walls"} if run["case"] in ("link", "patil")
                           else {"inlet", "outlet", "walls"})


@pytest.mark.integration
def test_smoke_liggghts_scripts_accepted(smoke: list[Path], tmp_path: Path) -> None:
    env = foam_environment()
    for folder in smoke:
        work = tmp_path / folder.parent.name / folder.name
        work.mkdir(parents=True)
        shutil.copy(folder / "particles.data", work)
        (work / "in.liggghts").write_text((folder / "in.liggghts").read_text() + "run 0\n")
        proc = subprocess.run(
            ["liggghts", "-in", "in.liggghts", "-var", "px", "1", "-var", "py", "1", "-var", "pz", "1",
             "-var", "restart", "none", "-var", "restarted", "0", "-echo", "none", "-log", "none"],
            cwd=work, env=env, capture_output=True, text=True, timeout=300,
        )
        out = proc.stdout + proc.stderr
        assert proc.returncode == 0 and "ERROR" not in out, f"{folder}:\n{out[-2000:]}"
        run = json.loads((folder / "run.json").read_text())
        atoms = re.search(r"^\s+(\d+) atoms", out, re.M)
        assert atoms and int(atoms.group(1)) == run["n_particles"], out[-2000:]
