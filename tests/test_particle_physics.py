"""harness.spec.particle_physics against the independent references and geometry."""

from __future__ import annotations

import numpy as np
import pytest

from harness.spec import particle_physics as pp
from harness.verification import references as ref


@pytest.mark.parametrize("d1,rho1,d2,rho2,e_pp,e_pw", [(1.2e-3, 1000.0, 1.2e-3, 1000.0, 0.95, 0.9),
                                                      (1.5e-3, 2525.0, 2.5e-3, 2525.0, 0.97, 0.8)])
def test_pair_damping_gives_each_pair_its_restitution(d1: float, rho1: float, d2: float, rho2: float,
                                                      e_pp: float, e_pw: float) -> None:
    masses = [pp.particle_mass(d1, rho1), pp.particle_mass(d2, rho2)]
    e = np.full((3, 3), e_pp)
    e[2, :] = e[:, 2] = e_pw
    k_n = pp.normal_stiffness(pp.reduced_mass(masses[0], masses[0]), e_pp, 1e-4)
    eta, gamma = pp.pair_damping(masses, e, k_n)
    for i in range(3):
        for j in range(3):
            if i == j == 2:
                assert eta[i, j] == gamma[i, j] == 0.0
                continue
            m_eff = ref.effective_mass(masses[i], masses[j] if j != 2 else None) if i != 2 else masses[j]
            assert ref.spring_dashpot_restitution(m_eff, k_n, eta[i, j]) == pytest.approx(e[i, j], rel=1e-12)
            assert gamma[i, j] == pytest.approx(eta[i, j] / m_eff, rel=1e-14)
    # the reference pair collides in exactly the collision time (report eq. 2)
    m_ref = ref.effective_mass(masses[0], masses[0])
    assert ref.collision_duration(m_ref, k_n, eta[0, 0]) == pytest.approx(1e-4, rel=1e-12)


def test_lattice_points_order_names_the_fastest_axis_first() -> None:
    xs, ys, zs = np.array([0.0, 1.0]), np.array([10.0, 20.0, 30.0]), np.array([100.0, 200.0])
    xzy = pp.lattice_points(xs, ys, zs, "xzy")
    assert xzy[:3].tolist() == [[0.0, 10.0, 100.0], [1.0, 10.0, 100.0], [0.0, 10.0, 200.0]]
    zyx = pp.lattice_points(xs, ys, zs, "zyx")
    assert zyx[:3].tolist() == [[0.0, 10.0, 100.0], [0.0, 10.0, 200.0], [0.0, 20.0, 100.0]]
    assert sorted(map(tuple, xzy.tolist())) == sorted(map(tuple, zyx.tolist())) and len(xzy) == 12
    with pytest.raises(ValueError, match="permutation"):
        pp.lattice_points(xs, ys, zs, "xxy")


def test_box_lattice_touches_the_walls_only_when_asked() -> None:
    d, lx, lz = 1e-3, 10.3e-3, 6.1e-3
    touching = pp.box_lattice(lx, lz, d, 5e-3, 1.25 * d, wall_touching=True)
    centred = pp.box_lattice(lx, lz, d, 5e-3, 1.25 * d)
    for pos in (touching, centred):
        assert pos[:, 0].min() >= d / 2 - 1e-15 and pos[:, 0].max() <= lx - d / 2 + 1e-15
        assert pos[:, 1].min() == pytest.approx(0.6 * d)  # 0.1 d above the floor
    assert touching[:, 0].min() == pytest.approx(d / 2) and touching[:, 2].max() == pytest.approx(lz - d / 2)
    assert centred[:, 0].min() == pytest.approx(lx - centred[:, 0].max())  # centred rows
    # sites_along: 8 columns of 1.25 d fit 10.3 mm (7 x 1.25 + 1 = 9.75 d), not 9
    assert len(np.unique(centred[:, 0])) == pp.sites_along(lx, d, 1.25 * d) == 8


def test_cell_lattice_puts_eight_particles_at_each_cells_quarter_points() -> None:
    pos = pp.cell_lattice((2.0, 4.0, 8.0), (3, 2, 1))
    assert len(pos) == 8 * 6
    cell = np.floor(pos / [2.0, 4.0, 8.0]).astype(int)
    assert len({tuple(c) for c in cell}) == 6
    assert np.allclose((pos / [2.0, 4.0, 8.0]) % 1.0 % 0.5, 0.25)


def test_layered_lattice_fills_layers_from_the_bottom() -> None:
    xs, ys, zs = np.arange(4.0), np.arange(3.0), np.arange(5.0)
    pos = pp.layered_lattice(xs, ys, zs, count=20 + 7)
    assert len(pos) == 27 and np.all(pos[:20, 1] == 0.0) and np.all(pos[20:, 1] == 1.0)
    assert len({tuple(p) for p in pos.tolist()}) == 27
    with pytest.raises(ValueError, match="do not fit"):
        pp.layered_lattice(xs, ys, zs, count=61)


def test_random_sequential_addition_places_every_sphere_without_overlap() -> None:
    box, counts, diameters = (0.02, 0.03, 0.01), [300, 100], [1.5e-3, 2.5e-3]
    pos, index = pp.random_sequential_addition(box, counts, diameters, seed=5)
    assert np.bincount(index).tolist() == counts
    assert np.all(index[:100] == 1)  # the largest type first
    d = np.asarray(diameters)[index]
    gaps = np.linalg.norm(pos[:, None] - pos[None], axis=2) - (d[:, None] + d[None]) / 2
    np.fill_diagonal(gaps, np.inf)
    assert gaps.min() >= 0.0
    assert np.all(pos - d[:, None] / 2 >= 0.0) and np.all(pos + d[:, None] / 2 <= box)
    again, _ = pp.random_sequential_addition(box, counts, diameters, seed=5)
    assert np.array_equal(pos, again)
    with pytest.raises(ValueError, match="too full"):
        pp.random_sequential_addition((0.005, 0.005, 0.005), [200], [1e-3], seed=1, max_attempts_per_particle=50)
