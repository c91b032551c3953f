"""The nightly-power runner (tests/nightly_power.py, issue 21 "Measured power") stays in
step with the code, and reads a night's verdict as the pipeline writes it."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

import pytest

REPO_ROOT = Path(__file__).resolve().parent.parent


def _module() -> ModuleType:
    sys.path.insert(0, str(REPO_ROOT / "tests"))  # it imports mutation_check beside it
    spec = importlib.util.spec_from_file_location("nightly_power", REPO_ROOT / "tests" / "nightly_power.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("nightly_power", module)
    spec.loader.exec_module(module)
    return module


POWER = _module()


@pytest.mark.parametrize("variant", POWER.VARIANTS, ids=lambda v: v.name)
def test_variant_text_matches_the_tree(variant, tmp_path: Path) -> None:
    """Each edit occurs exactly as often as it says, applied in order to a copy of the
    files it touches; a changed file then differs from the tree's."""
    for edit in variant.edits:
        dst = tmp_path / edit.path
        if not dst.exists():
            dst.parent.mkdir(parents=True, exist_ok=True)
            dst.write_text((REPO_ROOT / edit.path).read_text())
    POWER.apply_edits(tmp_path, variant.edits)
    for edit in variant.edits:
        assert (tmp_path / edit.path).read_text() != (REPO_ROOT / edit.path).read_text(), edit.path


def test_the_issue_list_of_nights() -> None:
    names = [v.name for v in POWER.VARIANTS]
    assert names == ["unchanged_1", "unchanged_2", "drag_K_x0.95", "gunn_h_x0.9", "muller_restitution_0.90",
                     "friction_halved"]
    assert [v.expect_red for v in POWER.VARIANTS] == [False, False, True, True, True, True]
    assert [v.rebuild for v in POWER.VARIANTS] == [False, False, True, True, False, False]


def test_a_stale_pattern_stops_the_runner(tmp_path: Path) -> None:
    (tmp_path / "f.C").write_text("return K;\n")
    with pytest.raises(SystemExit, match="expected 1 occurrence"):
        POWER.apply_edits(tmp_path, (POWER.Edit("f.C", "return 2*K;", "return K;"),))


def _line(**verdicts: str | None) -> dict[str, object]:
    return {"runs_verdict": verdicts.get("runs", "pass"), "verification_verdict": verdicts.get("verification", "pass"),
            "results_verdict": verdicts.get("results", "pass"), "verdict": verdicts.get("regression", "pass")}


def test_night_verdicts() -> None:
    comparison = {"quantities": [{"case": "muller", "run_id": "U0.9", "name": "eps_16mm", "verdict": "fail"},
                                 {"case": "muller", "run_id": "U0.6", "name": "eps_16mm", "verdict": "pass"}],
                  "performance": []}
    green = POWER.night_verdict(_line(), {"quantities": [], "performance": []}, 0, expect_red=False)
    assert green["verdict"] == "green" and green["failed"] == []
    caught = POWER.night_verdict(_line(regression="fail"), comparison, 1, expect_red=True)
    assert caught["verdict"] == "caught" and caught["failed"] == ["regression"]
    assert caught["flagged"] == ["muller/U0.9 eps_16mm"]
    by_check = POWER.night_verdict(_line(verification="fail"), None, 1, expect_red=True)
    assert by_check["verdict"] == "caught" and by_check["failed"] == ["verification"]
    assert POWER.night_verdict(_line(), None, 0, expect_red=True)["verdict"] == "NOT CAUGHT"
    assert POWER.night_verdict(_line(regression="fail"), comparison, 1, expect_red=False)["verdict"] == \
        "RED on an unchanged tree"
    assert POWER.night_verdict(None, None, 2, expect_red=True)["verdict"].startswith("no history line")
    table = POWER.markdown_table([{"night": "drag_K_x0.95", "what": "K x 0.95", "minutes": 41.0, **caught}])
    assert table[2].startswith("| drag_K_x0.95 | K x 0.95 | pass | pass | pass | fail | 1 | caught | muller/U0.9 eps_16mm |")


def _row(night: str, verdict: str) -> dict[str, object]:
    return {"night": night, "what": night, "stages": {s: "pass" for s in POWER.STAGES}, "failed": [],
            "flagged": [], "exit": 0, "verdict": verdict, "minutes": 60.0}


def test_the_record_is_kept_night_by_night(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A session that ends after two nights leaves a partial record; a later call at the same
    base commit finds those nights, one at another commit finds none; the sixth night makes it whole."""
    monkeypatch.setattr(POWER, "RECORD", tmp_path / "NIGHTLY_POWER.md")
    monkeypatch.setattr(POWER, "RECORD_ROWS", tmp_path / "NIGHTLY_POWER.json")
    names = [v.name for v in POWER.VARIANTS]
    rows = {names[1]: _row(names[1], "green"), names[0]: _row(names[0], "green")}
    POWER.write_night_record(rows, "a" * 40)
    text = POWER.RECORD.read_text()
    assert "- result: partial: 2 of 6 nights run (left: drag_K_x0.95, gunn_h_x0.9, muller_restitution_0.90, " \
           "friction_halved); so far unchanged nights green, every change caught" in text
    assert text.index("| unchanged_1 |") < text.index("| unchanged_2 |")  # the order of VARIANTS
    assert list(POWER.recorded_rows(POWER.RECORD_ROWS, "a" * 40)) == ["unchanged_1", "unchanged_2"]
    assert POWER.recorded_rows(POWER.RECORD_ROWS, "b" * 40) == {}
    assert POWER.recorded_rows(tmp_path / "none.json", "a" * 40) == {}

    rows.update({n: _row(n, "caught") for n in names[2:5]})
    rows[names[5]] = _row(names[5], "NOT CAUGHT")
    POWER.write_night_record(rows, "a" * 40)
    assert "- result: NOT as it should be\n" in POWER.RECORD.read_text()
    rows[names[5]] = _row(names[5], "caught")
    POWER.write_night_record(rows, "a" * 40)
    assert "- result: unchanged nights green, every change caught\n" in POWER.RECORD.read_text()
