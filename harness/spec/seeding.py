"""Initial particle beds (pure functions) and the LIGGGHTS `read_data` file.

Lattice beds place one or eight particles per cell of the report's cubic mesh,
layer by layer from the bottom up to the report's particle count when the spec gives
one; random beds place spheres one by one at uniformly drawn positions, rejecting
overlaps, largest type first (Goldschmidt, report ch. 5), reproducibly from the seed.
The placement itself is harness.spec.particle_physics; this module makes a Bed of it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from harness.spec.particle_physics import layered_lattice, random_sequential_addition


@dataclass(frozen=True)
class Bed:
    """Particles: positions (N x 3, m), diameters (N), densities (N), types (N, from 1)."""

    positions: np.ndarray
    diameters: np.ndarray
    densities: np.ndarray
    types: np.ndarray

    @property
    def count(self) -> int:
        return len(self.types)


def lattice_bed(
    xs: np.ndarray, ys: np.ndarray, zs: np.ndarray, diameter: float, density: float, type_id: int = 1,
    count: int | None = None,
) -> Bed:
    """The axis sites in layers, up to `count` (harness.spec.particle_physics.layered_lattice)."""
    pos = layered_lattice(xs, ys, zs, count)
    n = len(pos)
    return Bed(pos, np.full(n, diameter), np.full(n, density), np.full(n, type_id, dtype=int))


def random_bed(
    box: tuple[float, float, float],
    counts: list[int],
    diameters: list[float],
    densities: list[float],
    seed: int,
    max_attempts_per_particle: int = 2000,
) -> Bed:
    """Random sequential addition without overlaps in [0, Lx] x [0, Ly] x [0, Lz],
    largest type first (harness.spec.particle_physics.random_sequential_addition)."""
    pos, index = random_sequential_addition(box, counts, diameters, seed, max_attempts_per_particle)
    return Bed(pos, np.asarray(diameters, dtype=float)[index], np.asarray(densities, dtype=float)[index], index + 1)


def min_gap(bed: Bed) -> float:
    """Smallest surface gap between any two particles (negative = overlap); O(N log N)."""
    from scipy.spatial import cKDTree

    if bed.count < 2:
        return math.inf
    tree = cKDTree(bed.positions)
    pairs = tree.query_pairs(r=float(bed.diameters.max()), output_type="ndarray")
    if len(pairs) == 0:
        return math.inf
    d = np.linalg.norm(bed.positions[pairs[:, 0]] - bed.positions[pairs[:, 1]], axis=1)
    return float(np.min(d - (bed.diameters[pairs[:, 0]] + bed.diameters[pairs[:, 1]]) / 2))


def particles_data(bed: Bed, box: tuple[float, float, float], n_atom_types: int) -> str:
    """LIGGGHTS read_data text for atom_style granular (contracts/RUN_FOLDER.md): n_atom_types
    includes the wall material type, which holds no atoms."""
    Lx, Ly, Lz = box
    lines = [
        "LIGGGHTS data file written by harness generate (harness/spec/seeding.py)",
        "",
        f"{bed.count} atoms",
        f"{n_atom_types} atom types",
        "",
        f"0 {Lx!r} xlo xhi",
        f"0 {Ly!r} ylo yhi",
        f"0 {Lz!r} zlo zhi",
        "",
        "Atoms",
        "",
    ]
    rows = [
        f"{i + 1} {t} {d!r} {rho!r} {x!r} {y!r} {z!r}"
        for i, (t, d, rho, (x, y, z)) in enumerate(
            zip(bed.types.tolist(), bed.diameters.tolist(), bed.densities.tolist(), bed.positions.tolist())
        )
    ]
    return "\n".join(lines + rows) + "\n"


def write_particles_data(path: Path, bed: Bed, box: tuple[float, float, float], n_atom_types: int) -> None:
    path.write_text(particles_data(bed, box, n_atom_types))
