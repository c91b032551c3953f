"""Derived values against the numbers the report prints (small-scale-validation-report.txt)."""

from __future__ import annotations

import math

import pytest

from harness.spec.case_spec import CaseSpec
from harness.spec.derived import goldschmidt_counts, lattice_counts, mass_fraction, runs_of_tier
from harness.spec.loader import load_all_specs
from harness.spec.particle_physics import collision_time, particle_mass, reduced_mass


@pytest.fixture(scope="module")
def specs() -> dict[str, CaseSpec]:
    return load_all_specs()


# Tables 1-5: spring stiffness printed by the report
@pytest.mark.parametrize("case,k_n", [("muller", 440.0), ("link", 4.3e4), ("goldschmidt", 2290.3),
                                      ("patil", 646.0), ("li_janssen", 1950.0)])
def test_normal_stiffness_matches_report(specs: dict[str, CaseSpec], case: str, k_n: float) -> None:
    run = runs_of_tier(specs[case], "release")[0]
    assert run.contact.k_n[0, 0] == pytest.approx(k_n, rel=0.03)


@pytest.mark.parametrize("case", ["muller", "link", "goldschmidt", "patil", "li_janssen"])
def test_contact_pairs_recover_collision_time_and_restitution(specs: dict[str, CaseSpec], case: str) -> None:
    spec = specs[case]
    c = runs_of_tier(spec, "release")[0].contact
    masses = [particle_mass(p.diameter, p.density) for p in spec.particles]
    a, b = (t - 1 for t in spec.contact.reference_pair)
    # the reference pair collides in exactly tau_coll (report eq. 2)
    tau = collision_time(reduced_mass(masses[a], masses[b]), c.k_n[a, b], c.eta_n[a, b])
    assert tau == pytest.approx(spec.contact.collision_time, rel=1e-9)
    wall = len(masses)
    for i, m in enumerate(masses):
        # particle-wall: effective mass is the particle's; damping reproduces e_pw
        m_eff = m
        w0 = math.sqrt(c.k_n[i, wall] / m_eff)
        zeta = c.eta_n[i, wall] / (2 * math.sqrt(m_eff * c.k_n[i, wall]))
        e = math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2))
        assert e == pytest.approx(c.restitution[i, wall], rel=1e-9)
        assert w0 > 0
    # LIGGGHTS's relative damping: gamman = eta_n / m_eff per pair
    assert c.gamma_n[0, 0] == pytest.approx(c.eta_n[0, 0] / reduced_mass(masses[0], masses[0]), rel=1e-12)
    assert c.gamma_n[0, wall] == pytest.approx(c.eta_n[0, wall] / masses[0], rel=1e-12)
    assert c.dem_timestep == pytest.approx(spec.contact.collision_time / 32)
    assert (c.k_n == c.k_n[0, 0]).all()  # one k_n for all pairs


def test_goldschmidt_collision_times_of_larger_pairs(specs: dict[str, CaseSpec]) -> None:
    """Report ch. 5: small-large and large-large pairs last about 1.3e-4 and 2.1e-4 s."""
    spec = specs["goldschmidt"]
    c = runs_of_tier(spec, "release")[0].contact
    m1, m2 = (particle_mass(p.diameter, p.density) for p in spec.particles)
    assert collision_time(reduced_mass(m1, m2), c.k_n[0, 1], c.eta_n[0, 1]) == pytest.approx(1.3e-4, rel=0.05)
    assert collision_time(reduced_mass(m2, m2), c.k_n[1, 1], c.eta_n[1, 1]) == pytest.approx(2.1e-4, rel=0.05)


# Report ch. 5 prints N_1 = 29400 and "881000" (eq. 5 for X_1 = 0.25 and 0.75: 88,100
# with a stray digit, as eq. 5 gives 3 N_1(0.25)), N_2 = 20000 and 6700 (eq. 6), k_n = 2290.3 N/m
GOLDSCHMIDT_PRINTED = {0.25: (29_400, 20_000), 0.75: (88_100, 6_700)}


@pytest.mark.parametrize("x_small", [0.25, 0.75])
def test_goldschmidt_counts_eqs_5_6_are_the_reports(specs: dict[str, CaseSpec], x_small: float) -> None:
    """With d_1 = 1.52 mm, eqs. 5-6 give the printed N_1, N_2 to their printed digits."""
    spec = specs["goldschmidt"]
    small, large = spec.particles
    g = spec.geometry
    n1, n2 = goldschmidt_counts(x_small, 0.64, g.Lx, 0.15, g.Lz, small.diameter, large.diameter)
    p1, p2 = GOLDSCHMIDT_PRINTED[x_small]
    assert round(n1, -2) == p1 and round(n2, -2 if p2 < 10_000 else -3) == p2
    run = next(r for r in runs_of_tier(spec, "release") if r.conditions["X_small"] == x_small)
    assert run.type_counts == [n1, n2]
    # the table's 1.51 mm misses the printed N_1 by 2 % (29955, 89864)
    n1_table, _ = goldschmidt_counts(x_small, 0.64, g.Lx, 0.15, g.Lz, 1.51e-3, large.diameter)
    assert round(n1_table, -2) != p1


def test_goldschmidt_small_diameter_reproduces_printed_stiffness(specs: dict[str, CaseSpec]) -> None:
    """k_n from tau_coll = 1e-4 s for the small-small pair (report eq. 2): 2291.4 N/m
    with d_1 = 1.52 mm against the printed 2290.3 (1.51 mm: 2246.5, 1.9 % low)."""
    run = runs_of_tier(specs["goldschmidt"], "release")[0]
    assert run.contact.k_n[0, 0] == pytest.approx(2290.3, rel=1e-3)


# Report chapters 3, 4, 6, 7: the particles the report's model seeded
@pytest.mark.parametrize("case,run_id,count", [("muller", "U0.6", 9144), ("link", "B1", 45076),
                                               ("li_janssen", "Y0.2", 10508), ("patil", "M75_U1.20", 57876),
                                               ("patil", "M125_U1.20", 95004)])
def test_lattice_beds_hold_the_reports_counts(specs: dict[str, CaseSpec], case: str, run_id: str, count: int) -> None:
    runs = {r.run_id: r for r in runs_of_tier(specs[case], "release")}
    assert runs[run_id].n_particles == count
    assert runs[run_id].reductions == []


def test_li_janssen_bed_mass(specs: dict[str, CaseSpec]) -> None:
    """Report ch. 7: 10508 particles, M about 41.5 g."""
    run = runs_of_tier(specs["li_janssen"], "release")[0]
    p = specs["li_janssen"].particles[0]
    assert run.n_particles * particle_mass(p.diameter, p.density) == pytest.approx(41.5e-3, abs=0.05e-3)


@pytest.mark.parametrize("case,tier", [("muller", "smoke"), ("muller", "nightly"), ("link", "smoke"),
                                       ("link", "nightly"), ("li_janssen", "smoke"), ("li_janssen", "nightly")])
def test_reduced_beds_keep_every_lattice_site(specs: dict[str, CaseSpec], case: str, tier: str) -> None:
    spec = specs[case]
    for r in runs_of_tier(spec, tier):
        assert r.bed_height is not None
        sites = math.prod(len(a) for a in lattice_counts(r.bed, spec, r.Lx, r.Ly, r.Lz, r.bed_height))  # type: ignore[arg-type]
        assert r.n_particles == sites < spec.initial_bed.count  # type: ignore[union-attr]
        assert any("every lattice site" in note for note in r.reductions)


def test_goldschmidt_time_origin_is_the_end_of_settling(specs: dict[str, CaseSpec]) -> None:
    """Report ch. 5: "the first 2 s of simulation time is disregarded"; the 50 ms smoke
    tier never leaves the settling and keeps the raw time."""
    spec = specs["goldschmidt"]
    assert {r.time_origin for r in runs_of_tier(spec, "release")} == {2.0}
    assert {r.time_origin for r in runs_of_tier(spec, "nightly")} == {2.0}
    smoke = runs_of_tier(spec, "smoke")
    assert {r.time_origin for r in smoke} == {0.0}
    assert all(any("raw time" in note for note in r.reductions) for r in smoke)
    assert {r.time_origin for r in runs_of_tier(specs["li_janssen"], "release")} == {4.0}
    assert {r.time_origin for r in runs_of_tier(specs["muller"], "release")} == {0.0}


def test_schedule_scale_runs_the_schedule_faster(specs: dict[str, CaseSpec]) -> None:
    """Issue 21: the smoke tier (50 ms) runs Muller's inlet ramp 50 x and Li-Janssen's CO2
    feed 100 x faster (reduce.schedule_scale), so their runs differ inside it; the
    writers get the scaled feed and initial state, and the other tiers keep the spec's."""
    from harness.run_folder.generate import _thermal_options

    muller = {r.run_id: r for r in runs_of_tier(specs["muller"], "smoke")}
    assert muller["U0.6"].inlet_schedule == [(0.0, 0.4), (pytest.approx(0.02), 0.6)]
    assert muller["U0.9"].inlet_schedule == [(0.0, 0.4), (pytest.approx(0.02), 0.6), (pytest.approx(0.04), 0.9)]
    assert all(any("schedule x 0.02" in n for n in r.reductions) for r in muller.values())
    assert {r.time_origin for r in muller.values()} == {0.0}
    for tier, scale in (("smoke", 0.01), ("nightly", 1.0), ("release", 1.0)):
        for r in runs_of_tier(specs["li_janssen"], tier):
            assert r.schedule_scale == scale and r.time_origin == pytest.approx(4.0 * scale)
            assert r.species_schedule is not None
            assert (r.species_schedule.feed_ramp_start, r.species_schedule.feed_ramp_end) == (
                pytest.approx(3.75 * scale), pytest.approx(4.25 * scale))
            thermal = _thermal_options(r)
            assert thermal is not None and thermal.species_dictionary is not None
            assert thermal.species_dictionary["initialStateTime"] == pytest.approx(4.0 * scale)
            co2 = next(f for f in thermal.species_fields if f.name == "CO2")
            assert co2.inlet_ramp is not None
            (t_a, y_a), (t0, y0), (t1, y1) = co2.inlet_ramp
            assert (t_a, y_a, y0) == (0.0, 0.0, 0.0) and y1 == pytest.approx(r.inlet_co2_mass_fraction)
            assert (t0, t1) == (pytest.approx(3.75 * scale), pytest.approx(4.25 * scale))


def test_species_schedule_only_where_there_are_species(specs: dict[str, CaseSpec]) -> None:
    """Only Li-Janssen feeds a species; every other case's runs carry no feed schedule,
    whatever the tier's schedule_scale (Muller's smoke tier scales its inlet ramp only)."""
    for case, spec in specs.items():
        for tier in ("smoke", "nightly", "release"):
            for r in runs_of_tier(spec, tier):
                assert (r.species_schedule is not None) == (case == "li_janssen"), (case, tier, r.run_id)


def test_link_jet_velocities_preserve_flux(specs: dict[str, CaseSpec]) -> None:
    runs = {r.run_id: r for r in runs_of_tier(specs["link"], "release")}
    for run_id, u in (("B1", 55.0), ("B2", 82.5), ("B3", 59.58)):
        assert runs[run_id].conditions["U_jet_model"] == pytest.approx(u, rel=1e-3)
        assert runs[run_id].jet_schedule == [(0.0, pytest.approx(u, rel=1e-3))]


def test_patil_inlet_velocities_and_bed_counts(specs: dict[str, CaseSpec]) -> None:
    runs = {r.run_id: r for r in runs_of_tier(specs["patil"], "release")}
    for run_id, u in (("M75_U1.20", 1.343), ("M75_U1.54", 1.724), ("M75_U1.71", 1.914),
                      ("M125_U1.20", 1.343), ("M125_U1.54", 1.724)):
        assert runs[run_id].inlet_schedule == [(0.0, pytest.approx(u, abs=5e-4))]
        assert runs[run_id].jet_schedule == [(0.0, 0.0)]
    # report ch. 6: N_p = 57876 (75.76 g) and 95004 (124.36 g)
    assert runs["M75_U1.20"].n_particles == 57876
    assert runs["M125_U1.20"].n_particles == 95004
    m = particle_mass(1e-3, 2500.0)
    assert 57876 * m == pytest.approx(75.76e-3, rel=1e-3)


def test_li_janssen_co2_mass_fractions(specs: dict[str, CaseSpec]) -> None:
    runs = {r.run_id: r for r in runs_of_tier(specs["li_janssen"], "release")}
    for run_id, x in (("Y0.2", 0.282), ("Y0.4", 0.5116), ("Y0.6", 0.7021)):
        assert runs[run_id].inlet_co2_mass_fraction == pytest.approx(x, abs=2e-4)
    assert mass_fraction(1.0, 0.044, 0.028) == 1.0


def test_muller_ramp_and_monitors(specs: dict[str, CaseSpec]) -> None:
    runs = {r.run_id: r for r in runs_of_tier(specs["muller"], "release")}
    assert runs["U0.6"].inlet_schedule == [(0.0, 0.4), (1.0, 0.6)]
    assert runs["U0.9"].inlet_schedule == [(0.0, 0.4), (1.0, 0.6), (2.0, 0.9)]
    vf = {m.name: m for m in runs["U0.9"].monitors}["voidfraction_y16.5"]
    assert len(vf.boxes) == 16  # 2 dx boxes across 44 mm
    (x0, y0, z0), (x1, y1, z1) = vf.boxes[0]
    assert (y0, y1) == (pytest.approx(11 * 1.375e-3), pytest.approx(13 * 1.375e-3))
    assert (z0, z1) == (0.0, pytest.approx(0.01))


def test_goldschmidt_ramp(specs: dict[str, CaseSpec]) -> None:
    run = runs_of_tier(specs["goldschmidt"], "release")[0]
    assert run.inlet_schedule == [(0.0, 0.8), (1.8, 0.8), (2.0, 1.15)]


def test_tiers(specs: dict[str, CaseSpec]) -> None:
    release = [r for s in specs.values() for r in runs_of_tier(s, "release")]
    assert len(release) == 23
    per_case = {c: sum(r.case == c for r in release) for c in specs}
    assert per_case == {"muller": 2, "link": 3, "goldschmidt": 10, "patil": 5, "li_janssen": 3}
    for tier in ("smoke", "nightly"):
        runs = [r for s in specs.values() for r in runs_of_tier(s, tier)]
        assert len(runs) == sum(len(s.runs) for s in specs.values()) == 15  # every condition once
        for r in runs:
            a = r.tier_spec.averaging
            assert a.n_batches >= (3 if tier == "smoke" else 5)
            assert r.end_time / r.max_delta_t >= 50  # >= 50 CFD steps
            assert min(m.interval for m in r.monitors) <= a.batch_length / 2
    smoke_cost = sum(r.estimated_cost_s for s in specs.values() for r in runs_of_tier(s, "smoke"))
    # the whole smoke campaign on 2 cores within ~20 minutes (estimate in core-seconds)
    assert smoke_cost / 2 < 20 * 60


def test_nightly_tier_fits_two_hours_on_two_cores(specs: dict[str, CaseSpec]) -> None:
    """README.md, "Tiers": the whole nightly tier fits 2 hours on 2 cores (by the
    fallback figures of the cost model, harness.cost.model.FALLBACK, so that the budget
    does not depend on the machine running the test; README "Cost model")."""
    nightly_cost = sum(r.estimated_cost_s for s in specs.values() for r in runs_of_tier(s, "nightly"))
    assert nightly_cost / 2 < 2 * 3600


def test_bed_height_scale_keeps_the_bed_mass_ratio(specs: dict[str, CaseSpec]) -> None:
    """Patil nightly scales both beds: 125 g keeps about 88/54 times the particles of 75 g."""
    runs = {r.run_id: r for r in runs_of_tier(specs["patil"], "nightly")}
    light, heavy = runs["M75_U1.20"], runs["M125_U1.20"]
    assert heavy.bed_height / light.bed_height == pytest.approx(88 / 54, rel=1e-9)
    assert heavy.n_particles / light.n_particles == pytest.approx(88 / 54, rel=0.15)
    assert any("x 0.075" in note for note in light.reductions)
