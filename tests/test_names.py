"""Names are names (issue 22): every id that becomes a path component (case, run id,
campaign folder name) is refused in one line when it is '.', '..', empty, absolute or
holds a separator, and the folders the harness writes stay inside the folder given."""

from __future__ import annotations

import copy
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from contracts.names import NameError_, check_inside, check_name, name_problem
from harness.run_folder.generate import run_folder_path
from harness.spec.case_spec import CASES_DIR, SpecError, case_names, spec_path
from harness.spec.loader import parse_spec

BAD_NAMES = {".": "not a name", "..": "not a name", "": "is empty", "/etc": "absolute",
             "a/b": "separator", "a\\b": "separator", "../x": "separator"}


def _harness(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "harness", *args], capture_output=True, text=True,
                          env=env)


@pytest.mark.parametrize("value", list(BAD_NAMES))
def test_bad_names_are_refused_in_one_line(value: str) -> None:
    problem = name_problem(value)
    assert problem is not None and BAD_NAMES[value] in problem
    with pytest.raises(NameError_) as info:
        check_name("run id", value)
    assert "\n" not in str(info.value) and str(info.value).startswith("run id ")


@pytest.mark.parametrize("value", ["U0.9", "M75_U1.20", "U1.20_seed7", "a-b", "..a", "a.."])
def test_good_names_pass(value: str) -> None:
    assert check_name("run id", value) == value


@pytest.mark.parametrize("value", list(BAD_NAMES))
def test_spec_refuses_run_id(value: str) -> None:
    data = yaml.safe_load(spec_path("muller").read_text())
    data = copy.deepcopy(data)
    data["runs"][0]["id"] = value
    with pytest.raises(SpecError) as info:
        parse_spec(data, spec_path("muller"))
    assert info.value.key == "runs[0].id", str(info.value)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("value", [".", "..", "", "a/b"])
def test_spec_refuses_case_name(value: str) -> None:
    data = yaml.safe_load(spec_path("muller").read_text())
    data["case"] = value
    with pytest.raises(SpecError) as info:
        parse_spec(data, spec_path("muller"))
    assert info.value.key == "case", str(info.value)


@pytest.mark.parametrize("case,run_id", [("..", "U0.9"), ("muller", ".."), ("muller", "."),
                                         ("muller", ""), ("/tmp", "x"), ("muller", "a/../../b")])
def test_run_folder_path_stays_inside(tmp_path: Path, case: str, run_id: str) -> None:
    with pytest.raises(NameError_):
        run_folder_path(tmp_path / "out", case, run_id)
    assert run_folder_path(tmp_path / "out", "muller", "U0.9") == tmp_path / "out" / "muller" / "U0.9"


def test_check_inside_follows_symlinks(tmp_path: Path) -> None:
    out = tmp_path / "out"
    out.mkdir()
    (out / "muller").symlink_to(tmp_path)  # a link that leaves the output folder
    with pytest.raises(NameError_) as info:
        check_inside(out / "muller" / "U0.9", out, "run folder")
    assert "not inside" in str(info.value)
    check_inside(out / "x" / "y", out)


def test_builder_refuses_a_dotdot_target(tmp_path: Path) -> None:
    from harness.run_folder.builder import build_run_folder

    parent = tmp_path / "out" / "muller"
    parent.mkdir(parents=True)
    with pytest.raises(NameError_):
        build_run_folder(f"{parent}/..", None)  # type: ignore[arg-type]
    assert parent.is_dir() and sorted(p.name for p in (tmp_path / "out").iterdir()) == ["muller"]


def _cases_with_run_id(tmp_path: Path, run_id: str) -> Path:
    cases = tmp_path / "cases"
    for name in case_names(CASES_DIR):
        (cases / name).mkdir(parents=True)
        shutil.copy(CASES_DIR / name / "spec.yaml", cases / name / "spec.yaml")
    spec_file = cases / "muller" / "spec.yaml"
    data = yaml.safe_load(spec_file.read_text())
    data["runs"][0]["id"] = run_id
    spec_file.write_text(yaml.safe_dump(data, allow_unicode=True))
    return cases


@pytest.mark.parametrize("run_id", ["..", "."])
def test_generate_refuses_a_dot_run_id_in_one_line(tmp_path: Path, run_id: str) -> None:
    """The case of the issue: run id '..' made generate rename <out>/muller/.. (a traceback)."""
    cases = _cases_with_run_id(tmp_path, run_id)
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep").write_text("x")
    env = {**os.environ, "HARNESS_CASES_DIR": str(cases)}
    proc = _harness("generate", "--tier", "smoke", "--case", "muller", "--out", str(out), env=env)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "runs[0].id" in lines[0] and "Traceback" not in proc.stderr, proc.stderr
    assert sorted(p.name for p in out.iterdir()) == ["keep"]


@pytest.mark.parametrize("case", ["..", ".", "", "/tmp", "a/b"])
def test_generate_refuses_a_bad_case_option(tmp_path: Path, case: str) -> None:
    proc = _harness("generate", "--tier", "smoke", "--case", case, "--out", str(tmp_path / "out"))
    assert proc.returncode == 2, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and "--case" in proc.stderr, proc.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("campaign", ["..", "/"])
def test_report_refuses_a_campaign_without_a_name(campaign: str) -> None:
    """report/out/<campaign name>: a campaign '..' would write into report/ itself."""
    proc = _harness("report", "--campaign", campaign, "--no-pdf")
    assert proc.returncode == 2, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1 and "give --out" in proc.stderr, proc.stderr


def test_pipeline_report_dir_refuses_dotdot(tmp_path: Path) -> None:
    from harness.pipeline.driver import default_report_dir

    with pytest.raises(NameError_):
        default_report_dir(tmp_path, Path(".."))
    assert default_report_dir(tmp_path, Path("campaigns/smoke")) == tmp_path / "report" / "out" / "smoke"


# --- a rank count with no processor grid (issue 22, Link 12 x 84 x 7) ----------------------


@pytest.mark.parametrize("np_", [8, 16])
def test_generate_refuses_a_rank_count_without_a_grid(tmp_path: Path, np_: int) -> None:
    proc = _harness("generate", "--tier", "release", "--case", "link", "--np", str(np_),
                    "--out", str(tmp_path / "out"))
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "--np" in lines[0] and f"{np_} ranks have no x-z processor grid" in lines[0], lines
    assert "12 x 84 x 7" in lines[0] and "counts that work: 1, 2, 3, 4, 6, 7, 12, 14, 21, 28, 42" in lines[0], lines
    assert not (tmp_path / "out").exists()


def test_valid_rank_counts_of_link() -> None:
    from harness.run_folder.generate import decomposition, tier_runs, valid_rank_counts

    _, run = tier_runs("release", "link")[0]
    assert valid_rank_counts(run) == [1, 2, 3, 4, 6, 7, 12, 14, 21, 28, 42]
    assert decomposition(12, run) == (12, 1, 1) and decomposition(14, run) == (2, 1, 7)


def test_tmp_path_is_private_to_this_process(tmp_path: Path, request: pytest.FixtureRequest) -> None:
    """conftest.py gives each pytest process its own base folder (not pytest-current)."""
    base = Path(request.config.option.basetemp)
    assert base in tmp_path.parents and "pytest-current" not in str(tmp_path)


def test_bench_settles_in_a_folder_of_its_own(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Two benches settling at once (worktrees sharing .cache) used one .cache/bench/settle_run."""
    import numpy as np

    from harness.benchmark import muller
    from harness.commands import bench

    monkeypatch.setattr(muller, "CACHE", tmp_path / "bench")
    folders: list[Path] = []
    monkeypatch.setattr(muller, "build_run_folder", lambda work, _o: folders.append(work))
    monkeypatch.setattr(muller, "run_liggghts", lambda *_a, **_k: None)
    monkeypatch.setattr(muller, "settle_options", lambda: None)
    monkeypatch.setattr(muller, "read_dump", lambda _p: (np.zeros((muller.N_PARTICLES, 3)),
                                                         np.zeros(muller.N_PARTICLES)))
    monkeypatch.setattr(muller, "_cache_key", lambda: "k1")
    muller.settled_bed(log=lambda _m: None)
    monkeypatch.setattr(muller, "_cache_key", lambda: "k2")
    muller.settled_bed(log=lambda _m: None)
    assert len(folders) == 2 and folders[0] != folders[1] and str(os.getpid()) in str(folders[0])
    assert sorted(p.name for p in (tmp_path / "bench").iterdir()) == ["settled_bed_k1.npy", "settled_bed_k2.npy"]
    monkeypatch.setattr(bench, "REPO_ROOT", tmp_path)
    assert bench._private_work_folder() != bench._private_work_folder()
