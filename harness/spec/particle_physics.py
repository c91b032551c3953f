"""Particle physics that every run-folder writer shares (pure functions, SI units).

One place for the spheres' mass, the contact law and the initial placement of the
particles, so that `harness generate`, the verification beds, the benchmark bed and
the solver test fixture cannot drift apart:

- contact: the linear spring-dashpot of report eq. 2 (chapter 2), k_n from the
  collision time and restitution of a reference pair, eta_n per pair from its own
  effective mass (contracts/RUN_FOLDER.md, "in.liggghts"; coupling/README.md).
- lattice placement: the sites of a simple cubic lattice along each axis, the
  lattice in a chosen order, one layer filled evenly to a particle count, and k^3
  sites per mesh cell (the report's "one or eight particles per cell", ch. 3).
- packing: random sequential addition of non-overlapping spheres (Goldschmidt's
  random initial bed, report ch. 5), largest type first, reproducible from a seed.

`harness.verification.references` derives the contact law again on its own: the
checks compare the solvers with it, so it must not be this code.
"""

from __future__ import annotations

import math

import numpy as np

# --- spheres ---------------------------------------------------------------------------


def sphere_volume(diameter: float) -> float:
    return math.pi / 6.0 * diameter**3


def particle_mass(diameter: float, density: float) -> float:
    return density * math.pi / 6.0 * diameter**3


def reduced_mass(m_i: float, m_j: float | None) -> float:
    """m_i m_j / (m_i + m_j); a wall (m_j None) has infinite mass, so m_i."""
    return m_i if m_j is None else m_i * m_j / (m_i + m_j)


# --- contact law (report eq. 2) ------------------------------------------------------------


def normal_stiffness(m_eff: float, restitution: float, collision_time: float) -> float:
    """k_n giving contact duration tau for the linear spring-dashpot: from eq. 2 with
    eta_n = 2 sqrt(m k) (-ln e) / sqrt(pi^2 + ln^2 e):  k_n = m (pi^2 + ln^2 e) / tau^2."""
    ln_e = math.log(restitution)
    return m_eff * (math.pi**2 + ln_e**2) / collision_time**2


def normal_damping(m_eff: float, k_n: float, restitution: float) -> float:
    """eta_n for restitution e of a pair with effective mass m_eff (eq. 2 inverted)."""
    ln_e = math.log(restitution)
    return 2.0 * math.sqrt(m_eff * k_n) * (-ln_e) / math.sqrt(math.pi**2 + ln_e**2)


def collision_time(m_eff: float, k_n: float, eta_n: float) -> float:
    """Report eq. 2: tau = pi / sqrt(k_n / m_eff - (eta_n / (2 m_eff))^2)."""
    return math.pi / math.sqrt(k_n / m_eff - (eta_n / (2.0 * m_eff)) ** 2)


def pair_damping(masses: list[float], restitution: np.ndarray, k_n: float) -> tuple[np.ndarray, np.ndarray]:
    """(eta_n, gamma_n = eta_n / m_eff) per type pair, LIGGGHTS peratomtypepair order:
    particle types 1..T (masses), the wall last (type T+1, infinite mass).

    `restitution` is the (T+1) x (T+1) matrix of e; the wall-wall pair never meets
    and gets eta_n = gamma_n = 0 (LIGGGHTS still wants a value)."""
    n = len(masses) + 1
    wall = n - 1
    eta = np.zeros((n, n))
    gamma = np.zeros((n, n))
    for i in range(n):
        for j in range(n):
            if i == wall and j == wall:
                continue
            m_eff = reduced_mass(masses[i], masses[j] if j != wall else None) if i != wall else masses[j]
            eta[i, j] = normal_damping(m_eff, k_n, float(restitution[i, j]))
            gamma[i, j] = eta[i, j] / m_eff
    return eta, gamma


# --- lattice placement -----------------------------------------------------------------------


def lattice_axis(origin: float, spacing: float, length: float, radius: float, top: float | None = None) -> np.ndarray:
    """Sub-cell centres origin + (i + 1/2) spacing whose sphere lies strictly inside
    (0, length); with `top`, also centre + radius <= top (the bed surface)."""
    tol = 1e-9 * length
    i_max = int(math.ceil((length - origin) / spacing)) + 1
    c = origin + (np.arange(i_max) + 0.5) * spacing
    keep = (c - radius > tol) & (c + radius < length - tol)
    if top is not None:
        keep &= c + radius <= top + tol
    return c[keep]


def sites_along(length: float, diameter: float, spacing: float) -> int:
    """How many spheres of `diameter` fit in a row of `length` at `spacing` (at least 1)."""
    return max(1, int(np.floor((length - diameter) / spacing)) + 1)


def centred_axis(length: float, spacing: float, count: int) -> np.ndarray:
    """`count` sites at `spacing`, centred in [0, length]."""
    start = 0.5 * (length - (count - 1) * spacing)
    return start + spacing * np.arange(count)


def wall_to_wall_axis(length: float, diameter: float, count: int, overlap: float = 0.0) -> np.ndarray:
    """`count` evenly spaced sites whose first and last spheres touch the walls at 0 and
    `length` (overlap > 0: they reach that far into the walls)."""
    r = 0.5 * diameter
    return np.linspace(r - overlap, length - r + overlap, count)


def stacked_axis(first: float, spacing: float, count: int) -> np.ndarray:
    """`count` sites first, first + spacing, ... (layers from a floor, columns from a wall)."""
    return first + spacing * np.arange(count)


def lattice_points(xs: np.ndarray, ys: np.ndarray, zs: np.ndarray, order: str = "xzy") -> np.ndarray:
    """The (N, 3) centres of the lattice xs x ys x zs; `order` names the axes from the
    fastest to the slowest ("xzy": x fastest, then z, the y layers last)."""
    if sorted(order) != ["x", "y", "z"]:
        raise ValueError(f"order {order!r} is not a permutation of 'xyz'")
    axes = {"x": xs, "y": ys, "z": zs}
    slow_to_fast = order[::-1]
    grids = dict(zip(slow_to_fast, np.meshgrid(*(axes[a] for a in slow_to_fast), indexing="ij")))
    return np.column_stack([grids["x"].ravel(), grids["y"].ravel(), grids["z"].ravel()])


def box_lattice(lx: float, lz: float, diameter: float, y_max: float, spacing: float,
                wall_touching: bool = False) -> np.ndarray:
    """Simple cubic lattice of centres filling [0, lx] x [0, y_max] x [0, lz], z fastest:
    rows centred in x and z (wall_touching: the first and last columns touch the
    walls), the lowest layer 0.1 d above the floor."""
    def axis(length: float) -> np.ndarray:
        n = sites_along(length, diameter, spacing)
        if wall_touching and n > 1:
            return wall_to_wall_axis(length, diameter, n)
        return centred_axis(length, spacing, n)

    r = 0.5 * diameter
    ys = stacked_axis(r + 0.1 * diameter, spacing, sites_along(y_max, diameter, spacing))
    return lattice_points(axis(lx), ys, axis(lz), order="zyx")


def cell_lattice(cell_size: tuple[float, float, float], cells: tuple[int, int, int], per_axis: int = 2) -> np.ndarray:
    """per_axis^3 centres per mesh cell at the centres of its sub-cells (2: the quarter
    points, eight per cell), cell by cell: x cells fastest, then z, then y layers; within
    a cell z fastest, then y, then x."""
    dx, dy, dz = cell_size
    nx, ny, nz = cells
    q = (np.arange(per_axis) + 0.5) / per_axis
    return np.array([((i + a) * dx, (j + b) * dy, (k + c) * dz)
                     for j in range(ny) for k in range(nz) for i in range(nx)
                     for a in q for b in q for c in q])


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


def layered_lattice(xs: np.ndarray, ys: np.ndarray, zs: np.ndarray, count: int | None = None) -> np.ndarray:
    """The lattice in layers (x fastest, then z, then y). Without `count` every site;
    with it the layers fill from the bottom and stop at `count` particles: the full
    layers, then the remainder spread evenly over the next one (even_layer_sites).
    Raises ValueError if count exceeds the sites."""
    pos = lattice_points(xs, ys, zs, order="xzy")
    if count is None:
        return pos
    if count > len(pos):
        raise ValueError(f"{count} particles do not fit the {len(pos)} lattice sites of the bed")
    per_layer = len(xs) * len(zs)
    full, rest = divmod(count, per_layer)
    top = full * per_layer + even_layer_sites(len(xs), len(zs), rest)
    return np.concatenate([pos[: full * per_layer], pos[top]])


# --- random packing ------------------------------------------------------------------------------


def count_for_solid_fraction(solid_fraction: float, volume: float, diameter: float) -> int:
    """Spheres of `diameter` that fill `solid_fraction` of `volume`."""
    return int(round(solid_fraction * volume / (np.pi / 6 * diameter**3)))


def random_sequential_addition(
    box: tuple[float, float, float], counts: list[int], diameters: list[float], seed: int,
    max_attempts_per_particle: int = 2000,
) -> tuple[np.ndarray, np.ndarray]:
    """Non-overlapping spheres at uniformly drawn centres in [0, Lx] x [0, Ly] x [0, Lz].

    counts[t] spheres of diameters[t], placed type by type, largest diameter first;
    each candidate is kept if it overlaps no sphere placed before (a cell list of the
    largest diameter keeps the test to 27 neighbouring cells). Reachable up to a solid
    fraction of ~0.35 (the process jams at ~0.38). Returns (positions (N, 3), type
    indices from 0), in the order placed; raises ValueError when a sphere cannot be
    placed (the box is too full).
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
    k = 0
    for t in sorted(range(len(counts)), key=lambda t: -diameters[t]):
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
            if _overlaps(p, r, c, grid, pos, rad):
                continue
            pos[k], rad[k], types[k] = p, r, t
            grid.setdefault(c, []).append(k)  # type: ignore[arg-type]
            k += 1
            placed += 1
    return pos, types


def _overlaps(p: np.ndarray, r: float, c: tuple[int, ...], grid: dict[tuple[int, int, int], list[int]],
              pos: np.ndarray, rad: np.ndarray) -> bool:
    for dx in (-1, 0, 1):
        for dy in (-1, 0, 1):
            for dz in (-1, 0, 1):
                for j in grid.get((c[0] + dx, c[1] + dy, c[2] + dz), ()):
                    d = pos[j] - p
                    if d @ d < (rad[j] + r) ** 2:
                        return True
    return False
