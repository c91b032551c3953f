"""Initial particle beds (pure functions) and the LIGGGHTS `read_data` file.

Lattice beds place one or eight particles per cell of the report's cubic mesh
(harness.derived.lattice_axis gives the sites), layer by layer from the bottom up to
the report's particle count when the spec gives one; random beds place spheres one by
one at uniformly drawn positions, rejecting overlaps, largest type first
(Goldschmidt, report ch. 5), reproducibly from the seed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np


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


GOLDEN_FRACTION = (math.sqrt(5.0) - 1.0) / 2.0


def even_layer_sites(nx: int, nz: int, k: int) -> np.ndarray:
    """k of the nx x nz sites of one layer (flat index ix + nx iz), spread evenly.

    Row iz gets floor((iz+1) k/nz) - floor(iz k/nz) sites (the rows differ by at most
    one), at ix = floor((i + phase) nx/q) for i < q: evenly spaced along the row, so any
    w neighbouring sites of a row hold w q/nx within one. The phase of row iz is the
    fractional part of 1/2 + iz (sqrt(5) - 1)/2, so the gaps of neighbouring rows are
    shifted against each other (by 0.62 of their spacing) instead of lining up.
    """
    if not 0 <= k <= nx * nz:
        raise ValueError(f"{k} sites asked of a layer of {nx} x {nz}")
    out = []
    for iz in range(nz):
        q = (iz + 1) * k // nz - iz * k // nz
        phase = (0.5 + iz * GOLDEN_FRACTION) % 1.0
        ix = np.floor((np.arange(q) + phase) * nx / q).astype(int) if q else np.zeros(0, dtype=int)
        out.append(ix + nx * iz)
    return np.concatenate(out)


def lattice_bed(
    xs: np.ndarray, ys: np.ndarray, zs: np.ndarray, diameter: float, density: float, type_id: int = 1,
    count: int | None = None,
) -> Bed:
    """The axis sites, ordered x fastest, then z, then y (layers).

    Without `count` every site. With it the layers are filled from the bottom up and
    the filling stops at `count` particles: the full layers, then the remainder spread
    evenly over the next layer (even_layer_sites). Raises ValueError if count exceeds
    the sites.
    """
    y, z, x = np.meshgrid(ys, zs, xs, indexing="ij")
    pos = np.column_stack([x.ravel(), y.ravel(), z.ravel()])
    if count is not None:
        if count > len(pos):
            raise ValueError(f"{count} particles do not fit the {len(pos)} lattice sites of the bed")
        per_layer = len(xs) * len(zs)
        full, rest = divmod(count, per_layer)
        top = full * per_layer + even_layer_sites(len(xs), len(zs), rest)
        pos = np.concatenate([pos[: full * per_layer], pos[top]])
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
    """Random sequential addition without overlaps in [0, Lx] x [0, Ly] x [0, Lz].

    Types are placed largest first (then in order of decreasing diameter); a cell
    list of size max diameter keeps each overlap test to the 27 neighbouring cells.
    Raises ValueError when a particle cannot be placed (the box is too full).
    """
    rng = np.random.default_rng(seed)
    L = np.asarray(box, dtype=float)
    cell = max(diameters)
    ncell = np.maximum(1, np.floor(L / cell).astype(int))
    size = L / ncell
    grid: dict[tuple[int, int, int], list[int]] = {}
    total = sum(counts)
    pos = np.empty((total, 3))
    rad = np.empty(total)
    types = np.empty(total, dtype=int)
    dens = np.empty(total)
    k = 0
    order = sorted(range(len(counts)), key=lambda t: -diameters[t])
    for t in order:
        r = diameters[t] / 2
        lo, hi = np.full(3, r), L - r
        if np.any(hi <= lo):
            raise ValueError(f"type {t + 1} (d = {diameters[t]:g} m) does not fit the box")
        placed = 0
        attempts = 0
        batch = rng.uniform(lo, hi, size=(4096, 3))
        b = 0
        while placed < counts[t]:
            if b == len(batch):
                batch = rng.uniform(lo, hi, size=(4096, 3))
                b = 0
            p = batch[b]
            b += 1
            attempts += 1
            if attempts > max_attempts_per_particle * (placed + 1):
                raise ValueError(f"could not place particle {placed + 1} of type {t + 1}: box too full")
            c = tuple(np.minimum((p / size).astype(int), ncell - 1))
            ok = True
            for dx in (-1, 0, 1):
                for dy in (-1, 0, 1):
                    for dz in (-1, 0, 1):
                        for j in grid.get((c[0] + dx, c[1] + dy, c[2] + dz), ()):
                            d = pos[j] - p
                            if d @ d < (rad[j] + r) ** 2:
                                ok = False
                                break
                        if not ok:
                            break
                    if not ok:
                        break
                if not ok:
                    break
            if not ok:
                continue
            pos[k], rad[k], types[k], dens[k] = p, r, t + 1, densities[t]
            grid.setdefault(c, []).append(k)  # type: ignore[arg-type]
            k += 1
            placed += 1
    return Bed(pos, 2 * rad, dens, types)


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
    """LIGGGHTS read_data text for atom_style granular (RUN_FOLDER.md): n_atom_types
    includes the wall material type, which holds no atoms."""
    Lx, Ly, Lz = box
    lines = [
        "LIGGGHTS data file written by harness generate (harness/seeding.py)",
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
