"""The case-contacts check (harness/verification/case_contacts.py) without LIGGGHTS:
it takes every case's contact lines from the generated in.liggghts and tests every
pair of every spec; its oblique impacts are in the regimes their references need."""

from __future__ import annotations

import pytest

from harness.spec.case_spec import case_names, cases_dir_from_env, spec_path
from harness.spec.loader import load_spec
from harness.verification import case_contacts as cc


@pytest.mark.parametrize("case", case_names(cases_dir_from_env()))
def test_every_spec_pair_is_measured_with_the_generated_contact_lines(case: str) -> None:
    spec = load_spec(spec_path(case, cases_dir_from_env()))
    c = cc.generated_contacts(case)
    assert len(c.pairs) == len(spec.contact.pairs)
    assert {p.label for p in c.pairs} == {
        f"{case}_{min(t for t in pair.types if t != 'wall')}-"
        f"{'wall' if 'wall' in pair.types else max(pair.types)}" for pair in spec.contact.pairs}
    names = {line.split()[1] for line in c.lines if line.startswith("fix")}
    assert names == {"m_kn", "m_kt", "m_gn", "m_gt", "m_cof"}
    assert any(line.startswith("pair_style gran") for line in c.lines)
    assert c.floor.startswith("fix ") and "wall/gran" in c.floor
    assert c.dem_timestep == pytest.approx(spec.contact.collision_time / spec.contact.dem_substeps)
    for pair in c.pairs:
        # the sliding impact slides throughout, the sticking one sticks
        assert cc.sliding_margin(pair) > 1.5
        assert cc.sticking_speed(pair) < 3.5 * pair.friction * (1 + pair.restitution) * cc.NORMAL_SPEED


def test_a_halved_friction_in_the_generated_lines_is_measured_as_half(tmp_path) -> None:
    """The measurement reads what the generated lines say, not the spec: the same
    pair with its coefficientFriction line halved gives half the Coulomb impulse."""
    from dataclasses import replace

    c = cc.generated_contacts("patil")
    wall = next(p for p in c.pairs if p.other is None)
    halved = tuple(
        " ".join(w if k < 7 else f"{0.5 * float(w):.10g}" for k, w in enumerate(line.split()))
        if line.startswith("fix m_cof") else line for line in c.lines)
    m = cc.measure(replace(c, lines=halved), wall, cc.SLIDING_RATIO * cc.NORMAL_SPEED, tmp_path)
    assert m.tangential_change == pytest.approx(0.5 * wall.friction * (1 + wall.restitution) * cc.NORMAL_SPEED,
                                                rel=cc.FRICTION_TOL)
