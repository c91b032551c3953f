"""The mutation check (tests/mutation_check.py, `make mutation-check`) stays in step
with the code: every mutation's text occurs in the tree exactly as often as it says,
so a refactor that moves the mutated line makes this unit test fail instead of
turning a mutation into a silent no-op."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parent.parent


def _mutations():
    spec = importlib.util.spec_from_file_location("mutation_check", REPO_ROOT / "tests" / "mutation_check.py")
    module = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    sys.modules.setdefault("mutation_check", module)  # dataclasses look their module up
    spec.loader.exec_module(module)
    return module.MUTATIONS


@pytest.mark.parametrize("mutation", _mutations(), ids=lambda m: m.name)
def test_mutation_text_matches_the_tree(mutation) -> None:
    text_after: dict[str, str] = {}
    for edit in mutation.edits:
        text = text_after.get(edit.path) or (REPO_ROOT / edit.path).read_text()
        assert text.count(edit.old) == edit.count, f"{edit.path}: {edit.old!r}"
        text_after[edit.path] = text.replace(edit.old, edit.new)
    assert mutation.tests, "a mutation must name the tests that catch it"
    for arg in mutation.tests:
        if arg.startswith("tests/"):
            assert (REPO_ROOT / arg.split("::")[0]).is_file(), arg


def test_mutations_cover_the_issue_list() -> None:
    """The seven defects the suite must catch (drag, gas momentum sign, pressure
    gradient force, deposition, heat transfer, a spec value, friction), and the
    defects of the paths issue 21 found unchecked (sticking friction, a pair's damping,
    the adsorbed-mass basis, the heat of adsorption, heat transfer of moving particles,
    the local gas density in the drag, the void-fraction floor)."""
    names = [m.name for m in _mutations()]
    assert len(set(names)) == len(names)
    assert {"drag_K_x0.9", "KslUp_sign", "no_pressure_gradient_force", "centre_cell_deposition",
            "heat_transfer_off", "muller_restitution_0.90", "friction_halved",
            "sticking_damping_x0.05", "damping_of_the_reference_pair", "adsorbed_mass_wet_basis",
            "heat_of_adsorption_dropped", "heat_transfer_at_gas_speed", "drag_at_reference_density",
            "no_void_fraction_floor"} <= set(names)
