"""Spec validation: each class of bad input is a SpecError naming file, key and reason."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any, Callable

import pytest
import yaml

from harness.spec.case_spec import SpecError, parse_quantity, spec_path
from harness.spec.loader import load_all_specs, parse_spec

MULLER = spec_path("muller")


def _muller() -> dict[str, Any]:
    return yaml.safe_load(MULLER.read_text())


def test_all_specs_load() -> None:
    specs = load_all_specs()
    # found from cases/*/spec.yaml, in the order of the report's chapters 3-7
    assert list(specs) == ["muller", "link", "goldschmidt", "patil", "li_janssen"]
    assert [s.report_chapter for s in specs.values()] == [3, 4, 5, 6, 7]
    for spec in specs.values():
        assert spec.notes, f"{spec.case}: a spec lists its deviations in notes"


@pytest.mark.parametrize("text,dim,si", [("1.2 mm", "length", 1.2e-3), ("75 g", "mass", 0.075),
                                         ("1.8e-5 Pa s", "viscosity", 1.8e-5), ("-30 kJ/mol", "molar_energy", -3e4)])
def test_quantities_parse_to_si(text: str, dim: str, si: float) -> None:
    assert parse_quantity(text, dim) == pytest.approx(si)


@pytest.mark.parametrize("value,dim,word", [("1.2 kg", "length", "wrong unit"), (1.2, "length", "needs a unit"),
                                            ("1.2 furlongs", "length", "unknown unit"), ("abc", "length", "not a quantity")])
def test_bad_quantities(value: Any, dim: str, word: str) -> None:
    with pytest.raises(ValueError, match=word):
        parse_quantity(value, dim)


def _set(path: list[Any], value: Any) -> Callable[[dict[str, Any]], None]:
    def mutate(d: dict[str, Any]) -> None:
        node = d
        for k in path[:-1]:
            node = node[k]
        node[path[-1]] = value
    return mutate


def _delete(path: list[Any]) -> Callable[[dict[str, Any]], None]:
    def mutate(d: dict[str, Any]) -> None:
        node = d
        for k in path[:-1]:
            node = node[k]
        del node[path[-1]]
    return mutate


BAD: dict[str, tuple[Callable[[dict[str, Any]], None], str, str]] = {
    # name: (mutation, expected dotted key, word in the reason)
    "unknown key": (_set(["gas", "viscosty"], "1.8e-5 Pa s"), "gas.viscosty", "unknown key"),
    "missing value": (_delete(["geometry", "Lz"]), "geometry.Lz", "required value missing"),
    "wrong unit": (_set(["particles", 0, "diameter"], "1.2 kg"), "particles[0].diameter", "wrong unit"),
    "bare number": (_set(["geometry", "Lx"], 0.044), "geometry.Lx", "needs a unit"),
    "wrong type": (_set(["mesh", "cells"], [32, "many", 8]), "mesh.cells[1]", "integer"),
    "negative diameter": (_set(["particles", 0, "diameter"], "-1.2 mm"), "particles[0].diameter", "greater than 0"),
    "restitution above 1": (_set(["contact", "pairs", 0, "restitution"], 1.2), "contact.pairs[0].restitution", "less than or equal to 1"),
    "restitution zero": (_set(["contact", "pairs", 1, "restitution"], 0), "contact.pairs[1].restitution", "greater than 0"),
    "monitor outside": (_set(["monitors", 0, "elevation"], "200 mm"), "monitors[0]", "outside the domain"),
    "bed does not fit": (_set(["initial_bed", "height"], "300 mm"), "initial_bed.height", "does not fit"),
    "count above the sites": (_set(["initial_bed", "count"], 9409), "initial_bed.count", "do not fit the 9408 lattice sites"),
    "count lower bed": (_set(["initial_bed", "height"], "60 mm"), "initial_bed.count", "do not fit"),
    "count not whole": (_set(["initial_bed", "count"], 9143.5), "initial_bed.count", "integer"),
    "missing pair": (_delete(["contact", "pairs", 1]), "contact.pairs", "missing"),
    "averaging too long": (_set(["tiers", "smoke", "end_time"], "0.03 s"), "tiers.smoke", "end_time"),
}


@pytest.mark.parametrize("name", list(BAD))
def test_bad_spec_names_file_key_reason(name: str) -> None:
    mutate, key, word = BAD[name]
    data = copy.deepcopy(_muller())
    mutate(data)
    with pytest.raises(SpecError) as info:
        parse_spec(data, MULLER)
    err = info.value
    assert err.file == str(MULLER)
    assert err.key == key, str(err)
    assert word in err.reason, str(err)
    assert "\n" not in str(err)


def test_load_spec_checks_folder_name(tmp_path: Path) -> None:
    d = tmp_path / "link"
    d.mkdir()
    (d / "spec.yaml").write_text(MULLER.read_text())
    from harness.spec.loader import load_spec

    with pytest.raises(SpecError, match="does not match its folder"):
        load_spec(d / "spec.yaml")


def test_invalid_yaml(tmp_path: Path) -> None:
    from harness.spec.loader import load_spec

    d = tmp_path / "muller"
    d.mkdir()
    (d / "spec.yaml").write_text("case: [unclosed\n")
    with pytest.raises(SpecError, match="not valid YAML"):
        load_spec(d / "spec.yaml")


@pytest.mark.parametrize("ramp,point", [
    ([["2 s", "0.4 m/s"], ["1 s", "0.6 m/s"], ["3 s", "0.9 m/s"]], "point 1 (1 s) is not after point 0 (2 s)"),
    ([["0 s", "0.4 m/s"], ["1 s", "0.6 m/s"], ["1 s", "0.9 m/s"]], "point 2 (1 s) is not after point 1 (1 s)"),
])
def test_inlet_ramp_times_must_increase(ramp: list[list[str]], point: str) -> None:
    data = _muller()
    data["inlet"]["ramp"] = ramp
    with pytest.raises(SpecError) as info:
        parse_spec(data, MULLER)
    assert (info.value.key, info.value.reason) == ("inlet.ramp", f"times must increase: {point}")
    assert str(info.value).startswith(f"{MULLER}: inlet.ramp: times must increase")
    data["inlet"]["ramp"] = [["0 s", "0.4 m/s"], ["1 s", "0.6 m/s"], ["2 s", "0.9 m/s"]]
    assert parse_spec(data, MULLER).inlet.ramp[-1] == pytest.approx((2.0, 0.9))
