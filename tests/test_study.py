"""Parameter studies (issue 19): a study file -> one ordinary campaign, and its statistics.

Refusals go through the real command line (one line on stderr, nothing written); the run
folders are the real generator's, compared line by line with the base's; the study's
statistics are checked on synthetic results.json pairs with known differences against
scipy's Welch test; the end-to-end test runs the coupled solver on the smoke tier.
"""

from __future__ import annotations

import copy
import filecmp
import json
import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml
from scipy import stats

from harness.cost.calibration_file import CostModelChoice
from harness.cost.model import FALLBACK
from harness.spec.case_spec import CASES_DIR
from harness.spec.derived import cell_box_problem
from harness.study.generate import generate_study
from harness.study.overrides import OverrideError, apply_override
from harness.study.plan import cost_rows, load_plan
from postproc.study_results import compare_runs, format_table, study_results

REPO = Path(__file__).resolve().parents[1]
SENSITIVITY = CASES_DIR / "muller" / "studies" / "sensitivity.yaml"
FALLBACK_MODEL = CostModelChoice(FALLBACK, None)


def _smoke_study() -> dict[str, Any]:
    """The committed Müller study on the smoke tier (seconds to generate, not hours)."""
    data = yaml.safe_load(SENSITIVITY.read_text())
    data["tier"] = "smoke"
    for v in data["variants"]:
        v["overrides"] = {k.replace("tiers.validation.", "tiers.smoke."): val for k, val in v["overrides"].items()}
        if v["id"] == "averaging_x2":
            v["overrides"] = {"tiers.smoke.end_time": "0.08 s", "tiers.smoke.averaging.batch_length": "0.02 s"}
    return data


def _write(tmp_path: Path, data: dict[str, Any], name: str = "study.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def _harness(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    return subprocess.run([sys.executable, "-m", "harness", *args], capture_output=True, text=True, cwd=cwd, env=env)


# --- the committed study file ------------------------------------------------------


def test_the_muller_study_is_the_issue_s() -> None:
    plan = load_plan(SENSITIVITY)
    assert plan.study.case == "muller" and plan.study.tier == "validation" and plan.base.id == "U0.9"
    base = plan.base.spec
    # the spec's own values are the issue's starting points (0.1, 0.95), for every pair
    assert {p.friction for p in base.contact.pairs} == {0.1}
    assert {p.restitution for p in base.contact.pairs} == {0.95}
    by_id = {v.id: v for v in plan.variants}
    assert {p.friction for p in by_id["friction0.3"].spec.contact.pairs} == {0.3}
    assert {p.restitution for p in by_id["restitution0.85"].spec.contact.pairs} == {0.85}
    assert by_id["mesh16x64x4"].spec.mesh.cells == (16, 64, 4)
    assert by_id["drag_beetstra"].spec.gas.drag_model == "Beetstra"
    a = by_id["averaging_x2"].runs[0].tier_spec.averaging
    b = plan.base.runs[0].tier_spec.averaging
    assert (a.n_batches * a.batch_length, a.discard) == (2 * b.n_batches * b.batch_length, b.discard)
    # each variant is one run of the base's condition, on the validation protocol
    for m in plan.members:
        (r,) = m.runs
        assert r.run_id == m.id and r.conditions["U_in"] == pytest.approx(0.9)
        assert r.tier_spec.comparable_with_experiment


# --- refusals: one line, nothing written -----------------------------------------------


def _variant(data: dict[str, Any], overrides: dict[str, Any], vid: str = "v1") -> dict[str, Any]:
    data = copy.deepcopy(data)
    data["variants"] = [{"id": vid, "overrides": overrides}]
    return data


REFUSALS: list[tuple[str, Any, str]] = [
    # (what, change of the smoke study mapping, text the one line must hold)
    ("unknown top-level key", lambda d: {**d, "colour": "red"}, "colour: unknown key"),
    ("unknown variant key", lambda d: {**d, "variants": [{"id": "v1", "overrides": {"gas.drag_model": "Beetstra"},
                                                          "overides": {"mesh.cells": [16, 64, 4]}}]},
     "overides (variant v1): unknown key"),
    ("variant id with a separator", lambda d: _variant(d, {"contact.collision_time": "2e-4 s"}, "../up"),
     "contains a path separator"),
    ("duplicate variant id", lambda d: {**d, "variants": [d["variants"][0], d["variants"][0]]},
     "is already variants[0]'s id"),
    ("variant id = base id", lambda d: _variant(d, {"contact.collision_time": "2e-4 s"}, "U0.9"),
     "is already the base's id"),
    ("path not in the spec", lambda d: _variant(d, {"contact.frction": 0.3}),
     "variant v1: contact.frction: unknown key"),
    ("friction the spec refuses", lambda d: _variant(d, {"contact.pairs[*].friction": -0.1}),
     "variant v1: contact.pairs[*].friction: Input should be greater than or equal to 0"),
    ("restitution the spec refuses", lambda d: _variant(d, {"contact.pairs[1].restitution": 1.5}),
     "variant v1: contact.pairs[1].restitution: Input should be less than or equal to 1"),
    ("unknown drag law", lambda d: _variant(d, {"gas.drag_model": "Ergun"}), "variant v1: gas.drag_model: Input should be"),
    ("time without unit", lambda d: _variant(d, {"contact.collision_time": 2e-4}),
     "variant v1: contact.collision_time: needs a unit"),
    ("index past the end", lambda d: _variant(d, {"contact.pairs[5].friction": 0.3}),
     "variant v1: contact.pairs[5].friction: contact.pairs has 2 items"),
    ("key below a value", lambda d: _variant(d, {"contact.collision_time.value": "1 s"}),
     "contact.collision_time is a value"),
    ("another tier", lambda d: _variant(d, {"tiers.release.end_time": "60 s"}),
     "the study runs tier smoke: an override of tier release changes nothing it runs"),
    ("averaging past the end", lambda d: _variant(d, {"tiers.smoke.averaging.batch_length": "0.02 s"}),
     "variant v1: tiers.smoke.averaging.batch_length: the spec then fails at tiers.smoke"),
    ("a mesh the void-fraction boxes do not fit", lambda d: _variant(d, {"mesh.cells": [16, 64, 4]}),
     "passes through cell centres"),
    ("no change", lambda d: _variant(d, {"contact.pairs[*].friction": 0.1}),
     "variant v1: changes nothing"),
    ("unknown base run", lambda d: {**d, "base": {"run": "U0.7"}}, "base.run: 'U0.7' is not a run of muller"),
    ("unknown case", lambda d: {**d, "case": "nope"}, "case: unknown case 'nope'"),
    ("unknown tier", lambda d: {**d, "tier": "weekly"}, "tier: Input should be"),
]


@pytest.mark.parametrize("what,change,text", REFUSALS, ids=[r[0] for r in REFUSALS])
def test_bad_input_is_refused_in_one_line_before_anything_is_written(
        tmp_path: Path, capsys: pytest.CaptureFixture[str], what: str, change: Any, text: str) -> None:
    from harness.cli import main

    study = _write(tmp_path, change(_smoke_study()))
    campaign = tmp_path / "campaign"
    for action in ("generate", "run", "submit"):
        assert main(["study", action, str(study), "--campaign", str(campaign)]) == 2, what
        out = capsys.readouterr()
        lines = out.err.strip().splitlines()
        assert len(lines) == 1 and out.out == "", (what, out)
        assert text in lines[0] and str(study) in lines[0], (what, lines[0])
        assert not campaign.exists(), what


def test_the_command_line_exits_2_with_the_one_line(tmp_path: Path) -> None:
    study = _write(tmp_path, _variant(_smoke_study(), {"contact.pairs[*].friction": -0.1}))
    proc = _harness("study", "generate", str(study), "--campaign", str(tmp_path / "c"))
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr == (f"harness study generate: error: {study}: variant v1: contact.pairs[*].friction: "
                           "Input should be greater than or equal to 0\n")
    assert not (tmp_path / "c").exists()


def test_a_rank_count_with_no_grid_is_refused_before_writing(tmp_path: Path) -> None:
    study = _write(tmp_path, _smoke_study())
    proc = _harness("study", "generate", str(study), "--campaign", str(tmp_path / "c"), "--np", "3")
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "variant U0.9: --np: 3 ranks have no x-z processor grid" in proc.stderr
    assert not (tmp_path / "c").exists()


def test_a_campaign_of_something_else_is_refused(tmp_path: Path) -> None:
    from harness.execution.campaign_manifest import new_manifest

    study = _write(tmp_path, _smoke_study())
    other = tmp_path / "other"
    other.mkdir()
    (other / "campaign.json").write_text(json.dumps(new_manifest("smoke", REPO).to_json()))
    before = (other / "campaign.json").read_text()
    proc = _harness("study", "generate", str(study), "--campaign", str(other))
    assert proc.returncode == 2 and "not a study" in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    assert sorted(p.name for p in other.iterdir()) == ["campaign.json"]
    assert (other / "campaign.json").read_text() == before


def test_override_paths() -> None:
    data = {"a": {"b": [{"c": 1}, {"c": 2}]}, "d": 3}
    assert apply_override(data, "a.b[*].c", 5) == ["a.b[0].c", "a.b[1].c"] and data["a"]["b"] == [{"c": 5}, {"c": 5}]
    assert apply_override(data, "a.new.key", 1) == ["a.new.key"] and data["a"]["new"] == {"key": 1}
    for bad, why in (("a.b[2].c", "has 2 items"), ("d.e", "is a value"), ("a..b", "not a path"), ("a.b.c", "not a mapping")):
        with pytest.raises(OverrideError, match=why):
            apply_override(copy.deepcopy(data), bad, 0)


def test_cell_boxes_on_cell_centres_are_found() -> None:
    # 16 rows of 2.75 mm: the 2.75 mm box centred on the edge at 16.5 mm has centres on both edges
    row = [((0.0, 0.015125, 0.0), (0.00275, 0.017875, 0.01))]
    x, z = [(0.0, 0.044, 16)], [(0.0, 0.01, 4)]
    assert "passes through cell centres" in cell_box_problem(row, x, (0.176, 64), z)
    assert cell_box_problem(row, [(0.0, 0.044, 32)], (0.176, 128), [(0.0, 0.01, 8)]) is None  # the fine mesh
    tall = [((0.0, 0.01375, 0.0), (0.00275, 0.01925, 0.01))]
    assert cell_box_problem(tall, x, (0.176, 64), z) is None
    thin = [((0.0, 0.0155, 0.0), (0.00275, 0.0165, 0.01))]  # between two centres
    assert "holds no cell centre" in cell_box_problem(thin, x, (0.176, 64), z)


# --- generate: ordinary run folders that differ from the base exactly in the overrides ---


@pytest.fixture(scope="module")
def smoke_study(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    tmp = tmp_path_factory.mktemp("study")
    study = _write(tmp, _smoke_study())
    campaign = tmp / "campaign"
    generate_study(load_plan(study), campaign, cost=FALLBACK_MODEL)
    return study, campaign


def _differing_lines(a: Path, b: Path) -> dict[str, list[tuple[str, str]]]:
    """Per file that differs: the (base, variant) line pairs that differ (same line count)."""
    cmp = filecmp.dircmp(a, b)
    out: dict[str, list[tuple[str, str]]] = {}

    def walk(c: filecmp.dircmp[str], rel: str) -> None:
        assert not c.left_only and not c.right_only, (rel, c.left_only, c.right_only)
        for name in c.diff_files:
            la = (Path(c.left) / name).read_text().splitlines()
            lb = (Path(c.right) / name).read_text().splitlines()
            if name == "run.json":
                continue
            assert len(la) == len(lb), name
            out[rel + name] = [(x, y) for x, y in zip(la, lb) if x != y]
        for name, sub in c.subdirs.items():
            walk(sub, f"{rel}{name}/")

    walk(cmp, "")
    return out


def _json_diff(a: Any, b: Any, path: str = "") -> dict[str, tuple[Any, Any]]:
    if isinstance(a, dict) and isinstance(b, dict):
        out: dict[str, tuple[Any, Any]] = {}
        for k in sorted(set(a) | set(b)):
            out.update(_json_diff(a.get(k), b.get(k), f"{path}.{k}" if path else k))
        return out
    return {} if a == b else {path: (a, b)}


def test_generated_folders_differ_from_the_base_exactly_in_the_overrides(smoke_study: tuple[Path, Path]) -> None:
    _, campaign = smoke_study
    base = campaign / "muller" / "U0.9"
    title = ("# muller U0.9 (smoke): written by harness generate; no run command",)
    expected_files = {
        "friction0.3": {"in.liggghts": ["coefficientFriction peratomtypepair 2 0.3 0.3 0.3 0"]},
        "restitution0.85": {"in.liggghts": ["k_n = ", "property/global kn", "property/global gamman"]},
        # the cells; the 16 boxes of the 16.5 mm void-fraction row, 13.75-19.25 mm high
        "mesh16x64x4": {"system/blockMeshDict": ["(16 64 1)"],
                        "constant/couplingProperties": [" 0.01375 0)"] * 16 + [" 0.01925 0.00275)"] * 16},
        "drag_beetstra": {"constant/couplingProperties": ["dragModel Beetstra;"]},
        "averaging_x2": {"system/controlDict": ["endTime 0.08;", "maxDeltaT"]},
    }
    expected_json = {
        "friction0.3": set(),
        "restitution0.85": {"normal_stiffness"},
        # smoke: at 0.9 m/s (the ramp in 40 ms) the Courant limit of the base mesh binds, so
        # the coarser mesh takes fewer gas steps
        "mesh16x64x4": {"n_cells", "estimated_cost_s", "estimated_wall_s", "estimated_steps.gas"},
        "drag_beetstra": set(),
        "averaging_x2": {"end_time", "averaging.batch_length", "estimated_cost_s", "estimated_wall_s",
                         "estimated_steps.dem", "estimated_steps.gas"},
    }
    base_run = json.loads((base / "run.json").read_text())
    written = {v["id"]: v["overrides"] for v in yaml.safe_load(smoke_study[0].read_text())["variants"]}
    for vid, files in expected_files.items():
        variant = campaign / "muller" / vid
        lines = _differing_lines(base, variant)
        lines["in.liggghts"] = [(x, y) for x, y in lines.get("in.liggghts", []) if x not in title]
        lines = {f: ls for f, ls in lines.items() if ls}
        files = {f: w for f, w in files.items() if w}
        assert set(lines) == set(files), (vid, lines)
        for f, words in files.items():
            changed = [y for _, y in lines[f]]
            assert len(changed) == len(words), (vid, f, changed)
            assert all(any(w in y for w in words) for y in changed) and all(any(w in y for y in changed) for w in words), \
                (vid, f, changed)
        run = json.loads((variant / "run.json").read_text())
        diff = _json_diff(base_run, run)
        # the run id, the study block, and the monitor of a mesh variant's box: nothing else
        keys = {k for k in diff if not k.startswith("study.") and k != "run_id" and not k.startswith("monitors")}
        assert keys == expected_json[vid], (vid, keys)
        assert run["run_id"] == vid and run["study"]["variant"] == vid
        assert run["study"]["overrides"] == written[vid]
        assert run["spec_hash"] == base_run["spec_hash"] and run["spec_file"] == "cases/muller/spec.yaml"
    # the mesh variant's 16.5 mm void-fraction box is 5.5 mm tall, every other monitor as the base's
    mesh = json.loads((campaign / "muller" / "mesh16x64x4" / "run.json").read_text())
    assert mesh["monitors"][1:] == base_run["monitors"][1:]
    assert {k.split(".")[0] for k in _json_diff(base_run["monitors"][0], mesh["monitors"][0])} == {"boxes"}
    for (lo, hi), (blo, bhi) in zip(mesh["monitors"][0]["boxes"], base_run["monitors"][0]["boxes"]):
        assert hi[1] - lo[1] == pytest.approx(0.0055) and (lo[1] + hi[1]) / 2 == pytest.approx((blo[1] + bhi[1]) / 2)
    assert base_run["study"] == {**base_run["study"], "variant": "U0.9", "overrides": {}, "base": "U0.9"}


def test_the_campaign_manifest_records_the_study(smoke_study: tuple[Path, Path]) -> None:
    study, campaign = smoke_study
    manifest = json.loads((campaign / "campaign.json").read_text())
    record = manifest["study"]
    assert manifest["tier"] == "smoke" and record["name"] == "sensitivity" and record["base_run"] == "U0.9"
    assert record["base"]["run_dirs"] == ["muller/U0.9"] and record["base"]["overrides"] == {}
    written = yaml.safe_load(study.read_text())["variants"]
    assert [v["id"] for v in record["variants"]] == [v["id"] for v in written]
    assert [v["overrides"] for v in record["variants"]] == [v["overrides"] for v in written]
    assert set(manifest["runs"]) == {f"muller/{m}" for m in ["U0.9", *[v["id"] for v in written]]}
    assert {r["state"] for r in manifest["runs"].values()} == {"pending"}
    status = _harness("study", "status", str(study), "--campaign", str(campaign))
    assert status.returncode == 0 and status.stdout.strip().splitlines()[-1] == "6 pending", status.stdout
    # an edited study file is not this campaign's study any more
    edited = study.with_name("edited.yaml")
    edited.write_text(study.read_text().replace("0.3", "0.4"))
    proc = _harness("study", "run", str(edited), "--campaign", str(campaign))
    assert proc.returncode == 2 and "another version of the study file" in proc.stderr


def test_the_cost_estimate_changes_with_the_mesh_and_the_collision_time(tmp_path: Path) -> None:
    data = _smoke_study()
    data["tier"] = "validation"
    data["variants"] = [
        {"id": "mesh16x64x4", "overrides": {"mesh.cells": [16, 64, 4], "monitors[0].box_height": "5.5 mm"}},
        {"id": "tau2e-4", "overrides": {"contact.collision_time": "2e-4 s"}},
        {"id": "friction0.3", "overrides": {"contact.pairs[*].friction": 0.3}},
    ]
    rows = {r["run_id"]: r for r in cost_rows(load_plan(_write(tmp_path, data)), FALLBACK_MODEL, np_=2)}
    base, mesh, tau, friction = rows["U0.9"], rows["mesh16x64x4"], rows["tau2e-4"], rows["friction0.3"]
    assert mesh["cells"] * 8 == base["cells"] == 32 * 128 * 8
    assert mesh["estimated_core_s_by_phase"]["gas"] < base["estimated_core_s_by_phase"]["gas"] / 8
    assert mesh["estimated_core_s_by_phase"]["dem"] == base["estimated_core_s_by_phase"]["dem"]
    assert mesh["estimated_cost_s"] < base["estimated_cost_s"]
    assert tau["dem_timestep"] == pytest.approx(2 * base["dem_timestep"])
    assert tau["estimated_steps"]["dem"] * 2 == pytest.approx(base["estimated_steps"]["dem"], rel=1e-6)
    assert tau["estimated_cost_s"] < base["estimated_cost_s"]
    # what changes neither the mesh nor a time step costs the same
    assert friction["estimated_cost_s"] == base["estimated_cost_s"]


# --- the study's statistics on synthetic results ------------------------------------------


def _profile(name: str, batches: np.ndarray, x: list[float], experiment: dict[str, Any] | None = None) -> dict[str, Any]:
    q: dict[str, Any] = {"name": name, "kind": "profile", "quantity": "void_fraction", "unit": "-", "statistic": "mean",
                         "elevation": 0.0165, "x": x, "mean": batches.mean(axis=0).tolist(),
                         "ci95": [0.0] * len(x),
                         "diagnostics": [{"batch_means": batches[:, i].tolist()} for i in range(len(x))]}
    if experiment is not None:
        q["experiment"] = experiment
    return q


def _run(run_id: str, quantities: list[dict[str, Any]], state: str = "finished") -> dict[str, Any]:
    return {"case": "muller", "run_id": run_id, "tier": "validation", "state": state, "spec_hash": "sha256:x",
            "run_dir": f"muller/{run_id}", "quantities": quantities}


STUDY = {"name": "s", "title": "t", "case": "muller", "tier": "validation", "base_run": "U0.9", "file": "s.yaml",
         "file_hash": "sha256:y", "base": {"id": "U0.9", "overrides": {}},
         "variants": [{"id": "shifted", "overrides": {"gas.drag_model": "Beetstra"}},
                      {"id": "unfinished", "overrides": {"mesh.cells": [16, 64, 4]}}]}


def _exp(rms: float, bias: float, inside: float) -> dict[str, Any]:
    return {"file": "muller/U0.9_voidfraction_y16.4mm.csv", "comparable_with_experiment": True,
            "rms_difference": rms, "mean_bias": bias, "fraction_inside_ci": inside}


def test_study_statistics_on_runs_with_known_differences() -> None:
    rng = np.random.default_rng(19)
    x = [0.001375 + 0.00275 * i for i in range(6)]
    shift = np.array([0.0, 0.08, 0.0, -0.08, 0.0, 0.0])
    base_b = 0.5 + 0.01 * rng.standard_normal((10, 6))
    var_b = 0.5 + shift + 0.02 * rng.standard_normal((7, 6))  # other scatter and batch count
    base = _run("U0.9", [_profile("void_fraction_y16.5", base_b, x, _exp(0.05, -0.02, 0.3))])
    variant = _run("shifted", [_profile("void_fraction_y16.5", var_b, x, _exp(0.03, 0.01, 0.5))])
    result = study_results(STUDY, [base, variant, _run("unfinished", [], state="pending")])
    shifted, unfinished = result["variants"]
    (q,) = shifted["quantities"]
    assert q["difference"] == pytest.approx((var_b.mean(axis=0) - base_b.mean(axis=0)).tolist(), abs=1e-15)
    for i in range(6):
        welch = stats.ttest_ind(var_b[:, i], base_b[:, i], equal_var=False)
        assert q["p"][i] == pytest.approx(welch.pvalue, rel=1e-9)
        se = math.sqrt(var_b[:, i].var(ddof=1) / 7 + base_b[:, i].var(ddof=1) / 10)
        assert q["ci95"][i] == pytest.approx(stats.t.ppf(0.975, q["dof"][i]) * se, rel=1e-9)
        assert q["n_base"][i] == 10 and q["n_variant"][i] == 7
    # the two shifted points and only they differ at Holm's 5 % over the variant's points
    assert [p < 0.05 for p in q["p_holm"]] == [False, True, False, True, False, False]
    assert q["summary"]["n_significant"] == 2 and q["summary"]["max_abs_difference"] == pytest.approx(0.08, abs=0.02)
    change = q["agreement_change"]
    assert change["rms_difference"] == {"base": 0.05, "variant": 0.03, "change": pytest.approx(-0.02)}
    assert change["mean_bias"]["change"] == pytest.approx(0.03)
    assert change["fraction_inside_ci"]["change"] == pytest.approx(0.2)
    assert unfinished["quantities"] == [] and "not finished (state pending)" in unfinished["problems"][0]
    table = format_table(result)
    assert "shifted" in table and "2/6" in table and "-0.02" in table and "not finished" in table
    json.dumps(result, allow_nan=False)  # strict JSON, as written


def test_quantities_that_cannot_be_compared_point_by_point_are_named() -> None:
    rng = np.random.default_rng(1)
    b = 0.5 + 0.01 * rng.standard_normal((10, 4))
    base = _run("U0.9", [_profile("a", b, [1.0, 2.0, 3.0, 4.0]), _profile("only_base", b, [1.0, 2.0, 3.0, 4.0])])
    other = _run("shifted", [_profile("a", b[:, :3], [1.0, 2.0, 3.0])])
    quantities, problems = compare_runs(base, other)
    assert quantities == []
    assert any("a: the base and the variant have different points" in p for p in problems)
    assert "only_base: only the base has it" in problems
    # a pipeline-check tier has no agreement figures to change
    smoke = {**_profile("a", b, [1.0, 2.0, 3.0, 4.0]), "experiment": {"comparable_with_experiment": False}}
    (q,), _ = compare_runs(_run("U0.9", [smoke]), _run("shifted", [smoke]))
    assert q["agreement_change"] is None and q["difference"] == [0.0] * 4


# --- end to end on the smoke tier ------------------------------------------------------------


@pytest.mark.integration
@pytest.mark.toolchain
@pytest.mark.timeout(3600)
def test_study_generate_run_and_report_on_the_smoke_tier(tmp_path: Path) -> None:
    data = _smoke_study()
    data["variants"] = [v for v in data["variants"] if v["id"] in ("friction0.3", "drag_beetstra")]
    study = _write(tmp_path, data)
    campaign = tmp_path / "campaign"
    assert _harness("study", "generate", str(study), "--campaign", str(campaign)).returncode == 0
    proc = _harness("study", "run", str(study), "--campaign", str(campaign), "--no-progress", "--no-calibration")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "3 run(s) finished now" in proc.stdout
    again = _harness("study", "run", str(study), "--campaign", str(campaign), "--no-progress", "--no-calibration")
    assert again.returncode == 0 and "3 were already finished" in again.stdout, again.stdout + again.stderr
    report = _harness("study", "report", str(study), "--campaign", str(campaign))
    assert report.returncode == 0, report.stderr
    result = json.loads((campaign / "study_results.json").read_text())
    assert [v["variant"] for v in result["variants"]] == ["friction0.3", "drag_beetstra"]
    for v in result["variants"]:
        names = {q["name"] for q in v["quantities"]}
        assert {"void_fraction_y16.5", "particle_vertical_velocity_y15.125"} <= names, (v["variant"], v["problems"])
        for q in v["quantities"]:
            assert len(q["difference"]) == len(q["x"]) == 16
            assert q["agreement_change"] is None  # smoke: a pipeline check, no agreement figures
    assert "friction0.3" in report.stdout and "void_fraction_y16.5" in report.stdout
