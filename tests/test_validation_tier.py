"""The validation tier: the report's full model with the averaging shortened in length
only (cases/README.md), the tiers' comparable_with_experiment flag, and (integration)
blockMesh + checkMesh and a LIGGGHTS dry run of the Muller validation run folders."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

import pytest

from harness.spec.derived import ResolvedRun, runs_of_tier
from harness.toolchain_env import foam_environment
from harness.run_folder.generate import generate_campaign
from harness.spec.loader import load_all_specs, parse_spec
from harness.spec.case_spec import CaseSpec, SpecError, case_names

COMPARABLE = {"smoke": False, "nightly": False, "validation": True, "release": True}
NIGHT_S = 10 * 3600  # a night: 10 h of wall time
MIN_BATCHES = 10
SETTLE_AFTER_RAMP_S = 1.0


@pytest.fixture(scope="module")
def specs() -> dict[str, CaseSpec]:
    return load_all_specs()


def _last_ramp_time(spec: CaseSpec) -> float:
    return max((t for t, _ in spec.inlet.ramp), default=0.0)


@pytest.mark.parametrize("case", case_names())
def test_every_tier_states_whether_it_is_comparable(specs: dict[str, CaseSpec], case: str) -> None:
    for tier, comparable in COMPARABLE.items():
        assert getattr(specs[case].tiers, tier).comparable_with_experiment is comparable, (case, tier)


def test_a_tier_without_the_flag_is_a_spec_error(specs: dict[str, CaseSpec]) -> None:
    import yaml

    from harness.spec.case_spec import spec_path

    data = yaml.safe_load(spec_path("muller").read_text())
    del data["tiers"]["validation"]["comparable_with_experiment"]
    with pytest.raises(SpecError) as err:
        parse_spec(data, "muller/spec.yaml")
    assert err.value.key == "tiers.validation.comparable_with_experiment"


def _model(r: ResolvedRun) -> tuple[object, ...]:
    """What makes a run the experiment: box, mesh, inventory, conditions, inlet, monitors."""
    return (r.Lx, r.Ly, r.Lz, r.x_segments, r.y_cells, r.z_segments, tuple(r.type_counts), r.bed_height,
            r.seed, tuple(sorted(r.conditions.items())), tuple(r.inlet_schedule), r.jet_schedule,
            tuple((m.name, m.interval, tuple(m.boxes)) for m in r.monitors))


@pytest.mark.parametrize("case", case_names())
@pytest.mark.parametrize("tier", ["validation", "release"])
def test_comparable_tiers_are_the_report_model(specs: dict[str, CaseSpec], case: str, tier: str) -> None:
    """Nothing reduced: the same runs, beds, meshes, inventories, conditions and sampling as
    the release tier (the report's), replicates kept."""
    spec = specs[case]
    t = getattr(spec.tiers, tier)
    assert t.reduce is None and t.sample_interval is None and t.replicates == spec.tiers.release.replicates
    runs, release = runs_of_tier(spec, tier), runs_of_tier(spec, "release")
    assert [r.run_id for r in runs] == [r.run_id for r in release]
    for r, ref in zip(runs, release):
        assert _model(r) == _model(ref), r.run_id
        assert r.reductions == []


@pytest.mark.parametrize("case", case_names())
def test_validation_averaging_is_release_shortened_in_length_only(specs: dict[str, CaseSpec], case: str) -> None:
    spec = specs[case]
    val, rel = spec.tiers.validation, spec.tiers.release
    a = val.averaging
    assert a.method == rel.averaging.method
    assert val.end_time <= rel.end_time
    assert a.n_batches >= MIN_BATCHES
    assert a.discard + a.n_batches * a.batch_length <= val.end_time + 1e-9
    if a.method == "curve":
        # a transient (cooling, adsorption) is compared from the report's time origin
        assert a.discard == rel.averaging.discard
    else:
        # time averages start at least 1 s after the last inlet-ramp point
        assert a.discard >= _last_ramp_time(spec) + SETTLE_AFTER_RAMP_S - 1e-9
    if case == "muller":
        assert a.batch_length >= 0.5
    if case == "goldschmidt":
        (heights,) = [m for m in spec.monitors if m.type == "particleTypeHeight"]
        assert heights.interval == 1.0  # the report's 1 Hz sampling
        assert a.batch_length >= heights.interval and val.replicates == 5


def test_validation_tier_fits_a_night(specs: dict[str, CaseSpec]) -> None:
    """By the cost model's fallback figures (harness.cost.model.FALLBACK) at ideal scaling: the Muller tier on this
    machine's 2 cores, every other run on one 16-core node."""
    muller = sum(r.estimated_cost_s for r in runs_of_tier(specs["muller"], "validation"))
    assert muller / 2 < NIGHT_S
    for case in case_names()[1:]:
        for r in runs_of_tier(specs[case], "validation"):
            assert r.estimated_cost_s / 16 < NIGHT_S, r.run_id


@pytest.fixture(scope="module")
def muller_validation(tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    return generate_campaign("validation", tmp_path_factory.mktemp("campaign") / "validation", case="muller")


def test_muller_validation_run_folders(muller_validation: list[Path], specs: dict[str, CaseSpec]) -> None:
    assert [p.name for p in muller_validation] == ["U0.6", "U0.9"]
    for folder in muller_validation:
        run = json.loads((folder / "run.json").read_text())
        assert run["tier"] == "validation" and run["comparable_with_experiment"] is True
        assert run["n_particles"] == runs_of_tier(specs["muller"], "release")[0].n_particles
        assert run["end_time"] == 8.0 and run["tier_reductions"] == []
        assert run["averaging"] == {"method": "nobm", "discard": 3.0, "batch_length": 0.5, "n_batches": 10}
        assert re.search(r"^endTime\s+8(\.0)?;", (folder / "system/controlDict").read_text(), re.M)


@pytest.mark.integration
@pytest.mark.timeout(1200)
def test_muller_validation_mesh_and_liggghts_accepted(muller_validation: list[Path], tmp_path: Path) -> None:
    env = foam_environment()
    for folder in muller_validation:
        run = json.loads((folder / "run.json").read_text())
        for cmd in (["blockMesh"], ["checkMesh"]):
            proc = subprocess.run(cmd, cwd=folder, env=env, capture_output=True, text=True, timeout=600)
            assert proc.returncode == 0, f"{folder}: {cmd[0]} failed\n{(proc.stdout + proc.stderr)[-2000:]}"
        assert "Mesh OK." in proc.stdout
        cells = int(re.search(r"cells:\s+(\d+)", proc.stdout).group(1))  # type: ignore[union-attr]
        assert cells == run["n_cells"] == 32 * 128 * 8
        work = tmp_path / folder.name
        work.mkdir()
        shutil.copy(folder / "particles.data", work)
        (work / "in.liggghts").write_text((folder / "in.liggghts").read_text() + "run 0\n")
        proc = subprocess.run(
            ["liggghts", "-in", "in.liggghts", "-var", "px", "1", "-var", "py", "1", "-var", "pz", "1",
             "-var", "restart", "none", "-var", "restarted", "0", "-echo", "none", "-log", "none"],
            cwd=work, env=env, capture_output=True, text=True, timeout=600,
        )
        out = proc.stdout + proc.stderr
        assert proc.returncode == 0 and "ERROR" not in out, out[-2000:]
        atoms = re.search(r"^\s+(\d+) atoms", out, re.M)
        assert atoms and int(atoms.group(1)) == run["n_particles"], out[-2000:]


def test_headline_quantities_are_results_quantities(specs: dict[str, CaseSpec]) -> None:
    """The report's summary opens with them: canonical quantity names postproc writes."""
    from postproc.run_results import UNITS

    for case, spec in specs.items():
        assert spec.headline_quantities and set(spec.headline_quantities) <= set(UNITS), case


VALIDATION_BASELINE = Path(__file__).resolve().parents[1] / "cases" / "baselines" / "validation" / "results.json"


def test_committed_validation_baseline_is_the_experiment(specs: dict[str, CaseSpec]) -> None:
    """The committed Muller comparison (README, "First comparison with the experiment"):
    both conditions of the validation tier, made with the tier's averaging, comparable
    with the experiment, and an agreement figure for every void fraction profile."""
    results = json.loads(VALIDATION_BASELINE.read_text())
    spec = specs["muller"]
    averaging = spec.tiers.validation.averaging
    runs = {r["run_id"]: r for r in results["runs"]}
    assert results["tier"] == "validation" and not results["failures"]
    assert sorted(runs) == sorted(r.run_id for r in runs_of_tier(spec, "validation"))
    for run_id, run in runs.items():
        assert run["comparable_with_experiment"] is True and run["agreement"] == "computed", run_id
        assert run["averaging"]["discard"] == averaging.discard, run_id
        assert run["averaging"]["n_batches"] == averaging.n_batches, run_id
        assert run["averaging"]["batch_length"] == averaging.batch_length, run_id
        void = [q for q in run["quantities"] if q["quantity"] == "void_fraction"]
        assert len(void) == 2, run_id  # the MRI elevations 16.4 and 31.2 mm
        for q in void:
            exp = q["experiment"]
            assert exp["n_points"] - exp["n_outside_range"] >= 20, (run_id, q["name"])
            for metric in ("rms_difference", "mean_bias", "fraction_inside_ci"):
                assert isinstance(exp[metric], float), (run_id, q["name"], metric)
            assert all(d["n_batches"] == averaging.n_batches and not d["empty_batches"] for d in q["diagnostics"])
