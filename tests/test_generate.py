"""`harness generate` / `harness cases`: run folders per contracts/RUN_FOLDER.md, seeding,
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

from harness.toolchain_env import foam_environment
from harness.run_folder.generate import generate_campaign, initial_bed, tier_runs, write_run_folder
from harness.spec.particle_physics import even_layer_sites
from harness.spec.seeding import lattice_bed, min_gap, random_bed
from harness.spec.loader import load_all_specs
from harness.spec.case_spec import CASES_DIR, TIERS, case_names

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
    assert {r["case"] for r in release} == set(case_names(CASES_DIR))
    for row in release:
        assert set(row) >= {"case", "run_id", "conditions", "particles", "end_time", "estimated_cost_s"}
        assert row["particles"] > 0 and row["estimated_cost_s"] > 0
        # the per-phase prediction is the total, split
        assert sum(row["estimated_core_s_by_phase"].values()) == pytest.approx(row["estimated_cost_s"], rel=1e-4)
        assert row["estimated_steps"]["dem"] > 0 and row["estimated_steps"]["gas"] > 0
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
    from harness.spec.seeding import Bed

    for folder in smoke:
        rows = (folder / "particles.data").read_text().split("Atoms\n\n", 1)[1].split()
        a = np.array(rows, dtype=float).reshape(-1, 7)
        bed = Bed(a[:, 4:7], a[:, 2], a[:, 3], a[:, 1].astype(int))
        assert min_gap(bed) >= -1e-12, folder
        run = json.loads((folder / "run.json").read_text())
        assert bed.count == run["n_particles"]


def _atoms(folder: Path) -> np.ndarray:
    """particles.data Atoms rows: id type diameter density x y z; checks the header count."""
    text = (folder / "particles.data").read_text()
    head, rows = text.split("Atoms\n\n", 1)
    a = np.array(rows.split(), dtype=float).reshape(-1, 7)
    assert f"{len(a)} atoms" in head.splitlines()
    return a


def test_goldschmidt_smoke_keeps_raw_time(smoke: list[Path]) -> None:
    """The 50 ms smoke tier ends inside the 2 s settling: time_origin 0, said in tier_reductions."""
    for folder in smoke:
        run = json.loads((folder / "run.json").read_text())
        if run["case"] == "goldschmidt":
            assert run["time_origin"] == 0.0
            assert any("raw time" in note for note in run["tier_reductions"])


def test_lattice_bed_fills_layers_from_the_bottom() -> None:
    xs, ys, zs = np.arange(5) * 1.0, np.arange(4) * 1.0, np.arange(3) * 1.0
    bed = lattice_bed(xs, ys, zs, 0.5, 1000.0, count=2 * 15 + 7)
    assert bed.count == 37
    levels, per_level = np.unique(bed.positions[:, 1], return_counts=True)
    assert levels.tolist() == [0.0, 1.0, 2.0] and per_level.tolist() == [15, 15, 7]
    top = bed.positions[bed.positions[:, 1] == 2.0]
    assert sorted(np.bincount(top[:, 2].astype(int), minlength=3).tolist()) == [2, 2, 3]
    assert len({tuple(p) for p in bed.positions}) == 37  # distinct lattice sites
    assert lattice_bed(xs, ys, zs, 0.5, 1000.0).count == 60 == lattice_bed(xs, ys, zs, 0.5, 1000.0, count=60).count
    with pytest.raises(ValueError, match="do not fit"):
        lattice_bed(xs, ys, zs, 0.5, 1000.0, count=61)


# the partly filled top layers of the report's beds (Muller, Link, Li-Janssen) and edge cases
@pytest.mark.parametrize("nx,nz,k", [(32, 6, 120), (25, 14, 276), (40, 6, 188), (25, 14, 14), (32, 6, 7),
                                     (25, 14, 349), (5, 3, 15), (5, 3, 0), (1, 1, 1)])
def test_partial_layer_is_spread_evenly(nx: int, nz: int, k: int) -> None:
    sites = even_layer_sites(nx, nz, k)
    assert len(sites) == len(set(sites.tolist())) == k and ((sites >= 0) & (sites < nx * nz)).all()
    ix, iz = sites % nx, sites // nx
    rows = np.bincount(iz, minlength=nz)
    assert rows.max() - rows.min() <= 1
    for row in range(nz):
        occupied = np.zeros(nx, dtype=int)
        occupied[ix[iz == row]] = 1
        q = rows[row]
        for w in range(1, nx + 1):  # every run of w neighbouring sites holds w q / nx within one
            windows = np.convolve(occupied, np.ones(w, dtype=int), mode="valid")
            assert (np.abs(windows - w * q / nx) < 1 + 1e-9).all(), (row, w)


# the report's model counts (chapters 3-7) on every tier that keeps the full bed
FULL_BED_TIERS = [t for t in TIERS if all(getattr(s.tiers, t).reduce is None for s in load_all_specs().values())]
REPORT_COUNTS = {("muller", "U0.6"): 9144, ("muller", "U0.9"): 9144, ("link", "B1"): 45076, ("link", "B2"): 45076,
                 ("link", "B3"): 45076, ("li_janssen", "Y0.2"): 10508, ("li_janssen", "Y0.4"): 10508,
                 ("li_janssen", "Y0.6"): 10508, ("patil", "M75_U1.20"): 57876, ("patil", "M75_U1.54"): 57876,
                 ("patil", "M75_U1.71"): 57876, ("patil", "M125_U1.20"): 95004, ("patil", "M125_U1.54"): 95004}
# Goldschmidt: eqs. 5-6 with d_1 = 1.52 mm, printed as N_1 = 29400 / 88100, N_2 = 20000 / 6700
GOLDSCHMIDT_COUNTS = {"X1_0.25": (29367, 20041), "X1_0.75": (88102, 6680)}


@pytest.mark.integration  # writes every full-bed run folder (about 30 s per tier)
@pytest.mark.parametrize("tier", FULL_BED_TIERS)
def test_full_bed_run_folders_hold_the_reports_counts(tier: str, tmp_path: Path) -> None:
    folders = []
    for case in ("muller", "link", "li_janssen", "patil"):
        folders += generate_campaign(tier, tmp_path, case=case)
    assert {(f.parent.name, f.name) for f in folders} == set(REPORT_COUNTS)
    for folder in folders:
        a = _atoms(folder)
        assert len(a) == REPORT_COUNTS[(folder.parent.name, folder.name)], folder
        run = json.loads((folder / "run.json").read_text())
        assert run["n_particles"] == len(a)
        d = a[:, 2] / 2
        box = np.array([run_box(folder)])
        assert (a[:, 4:7] - d[:, None] > 0).all() and (a[:, 4:7] + d[:, None] < box).all()
        if folder.parent.name == "muller":
            # 47 full layers of 32 x 6, then 120 spread over the 48th: 20 in each row of 32
            levels, per_level = np.unique(np.round(a[:, 5], 9), return_counts=True)
            assert len(levels) == 48 and set(per_level[:-1].tolist()) == {192} and per_level[-1] == 120
            top = a[np.round(a[:, 5], 9) == levels[-1]]
            assert set(np.unique(np.round(top[:, 6], 9), return_counts=True)[1].tolist()) == {20}
    # Goldschmidt: the first seed of each mass fraction (the others differ by the seed only)
    for path, r in tier_runs(tier, case="goldschmidt"):
        if r.seed != 1:
            continue
        folder = write_run_folder(tmp_path / r.case / r.run_id, r, path, 1, initial_bed(r))
        a = _atoms(folder)
        n1, n2 = GOLDSCHMIDT_COUNTS[r.run_id.rsplit("_seed", 1)[0]]
        assert (a[:, 1] == 1).sum() == n1 and (a[:, 1] == 2).sum() == n2
        run = json.loads((folder / "run.json").read_text())
        assert run["time_origin"] == 2.0  # report ch. 5: the first 2 s are disregarded
        assert [t["diameter"] for t in run["particle_types"]] == [pytest.approx(1.52e-3), pytest.approx(2.49e-3)]


def run_box(folder: Path) -> tuple[float, float, float]:
    lines = (folder / "particles.data").read_text().splitlines()[:10]
    return tuple(float(next(l for l in lines if l.endswith(f"{ax}lo {ax}hi")).split()[1]) for ax in "xyz")  # type: ignore[return-value]


# --- bad input through the command line -------------------------------------------------


def _mutated_cases(tmp_path: Path, case: str, path: list[object], value: object) -> Path:
    cases = tmp_path / "cases"
    for name in case_names(CASES_DIR):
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
    ("muller", ["initial_bed", "count"], 9409, "initial_bed.count"),                  # more than the sites
    ("muller", ["inlet", "ramp"], [["2 s", "0.4 m/s"], ["1 s", "0.6 m/s"], ["3 s", "0.9 m/s"]],
     "inlet.ramp"),                                                                   # time goes back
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
