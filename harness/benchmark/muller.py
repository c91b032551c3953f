"""The benchmark bed (report table 1) and its settled initial state.

9240 spheres of 1.2 mm, 1000 kg/m^3 in 44 x 176 x 10 mm, mesh 32 x 128 x 8,
U = 0.6 m/s, e = 0.95, mu = 0.1, tau_coll = 1e-4 s. The settled bed comes from a
LIGGGHTS-alone settling run (cached under .cache/bench/, keyed by its inputs; each
process settles in a folder of its own and publishes the cache file atomically).
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np

from harness.run_folder.builder import build_run_folder
from harness.run_folder.options import DemAloneScript, RunFolderOptions
from harness.spec.particle_physics import centred_axis, lattice_points, stacked_axis
from harness.toolchain_env import REPO_ROOT
from harness.verification.liggghts import ContactSpec, ParticleType, material_block, run_liggghts
from harness.verification.verification_case import Box, VerificationCase, run_folder_options

BOX = Box(0.044, 0.176, 0.010, 32, 128, 8)
PARTICLE = ParticleType(1.2e-3, 1000.0)
N_PARTICLES = 9240
TAU_COLL = 1e-4
RESTITUTION = 0.95
FRICTION = 0.1
U_IN = 0.6
RHO_GAS = 1.2
MU_GAS = 1.8e-5
MAX_DELTA_T = 1e-3
CONTACT = ContactSpec.from_collision_time(PARTICLE, TAU_COLL, RESTITUTION, RESTITUTION, FRICTION, FRICTION)
LATTICE_SPACING = 1.25e-3  # 35 x 33 x 8 sites = 9240 exactly
SETTLE_TIME = 0.1
SETTLE_DAMPING = 2e-5  # N s/m, fix viscous: rate 22 1/s on a 0.9 mg particle, settling only
CACHE = REPO_ROOT / ".cache" / "bench"


def lattice() -> np.ndarray:
    """35 x 8 columns, 33 layers at 1.25 mm, jittered by 2 % of d so that the
    simple-cubic stack does not stay balanced (seeded: reproducible)."""
    s = LATTICE_SPACING
    xs, zs = centred_axis(BOX.lx, s, 35), centred_axis(BOX.lz, s, 8)
    ys = stacked_axis(0.5 * PARTICLE.diameter + 0.05e-3, s, 33)
    pos = lattice_points(xs, ys, zs, order="zyx")
    rng = np.random.default_rng(9240)
    pos[:, [0, 2]] += rng.uniform(-0.02, 0.02, size=(len(pos), 2)) * PARTICLE.diameter
    assert len(pos) == N_PARTICLES
    return pos


def bench_case(positions: np.ndarray, end_time: float, decomposition: tuple[int, int, int] = (1, 1, 1),
               inlet_velocity: float = U_IN) -> VerificationCase:
    return VerificationCase(
        box=BOX, types=[PARTICLE], contact=CONTACT, particle_type=np.ones(len(positions), dtype=int),
        positions=positions, inlet_table=[(0.0, inlet_velocity), (100.0, inlet_velocity)], end_time=end_time,
        tau_coll=TAU_COLL, rho_gas=RHO_GAS, mu_gas=MU_GAS, max_delta_t=MAX_DELTA_T,
        decomposition=decomposition,
    )


def _cache_key() -> str:
    # the contact lines themselves: a change of the contact law resettles the bed
    inputs = {"lattice": lattice().round(12).tolist(), "contact": CONTACT.__dict__, "settle": SETTLE_TIME, "damping": SETTLE_DAMPING,
              "particle": PARTICLE.__dict__, "box": BOX.__dict__, "tau": TAU_COLL,
              "contact_lines": material_block([PARTICLE], CONTACT, TAU_COLL / 32)}
    return hashlib.sha256(json.dumps(inputs, sort_keys=True).encode()).hexdigest()[:16]


def settle_options() -> RunFolderOptions:
    """The lattice bed's run folder with in.settle: LIGGGHTS alone for SETTLE_TIME with
    a light viscous damping, then the settled positions and velocities to settled.dump."""
    options = run_folder_options(bench_case(lattice(), SETTLE_TIME), "settle")
    assert options.dem is not None
    n_steps = int(round(SETTLE_TIME / (TAU_COLL / 32)))
    script = DemAloneScript("settle", (
        f"fix settle_damping all viscous {SETTLE_DAMPING}", f"run {n_steps}",
        'write_dump all custom settled.dump id x y z vx vy vz modify sort id format "%d %.12g %.12g %.12g %.6g %.6g %.6g"'))
    return replace(options, dem=replace(options.dem, alone_scripts=(script,)))


def settled_bed(log=print) -> np.ndarray:
    """Positions (N, 3) of the bed after SETTLE_TIME s under gravity, from cache if there."""
    path = CACHE / f"settled_bed_{_cache_key()}.npy"
    if path.is_file():
        return np.load(path)
    log(f"[bench] settling the bed with LIGGGHTS alone ({SETTLE_TIME} s, cached to {path}) ...")
    # a settling folder of this process's own: two benches settling at once (worktrees
    # sharing .cache) do not write into one folder (issue 22)
    CACHE.mkdir(parents=True, exist_ok=True)
    scratch = Path(tempfile.mkdtemp(prefix=f"settle_run.{os.getpid()}.", dir=CACHE))
    work = scratch / "settle_run"
    try:
        build_run_folder(work, settle_options())
        run_liggghts(work / "in.settle", work, timeout_s=1800)
        pos, speed = read_dump(work / "settled.dump")
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    log(f"[bench] settled: bed top {pos[:, 1].max() * 1e3:.2f} mm, particle speed mean {speed.mean():.2e} max {speed.max():.2e} m/s")
    if len(pos) != N_PARTICLES:
        raise RuntimeError(f"settling lost particles: {len(pos)} of {N_PARTICLES}")
    # published whole: a reader sees the old file, no file, or the complete new one
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    with open(tmp, "wb") as f:
        np.save(f, pos)
    os.replace(tmp, path)
    return pos


def read_dump(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Positions (N, 3) and speeds (N,) of a `write_dump ... id x y z vx vy vz` file."""
    lines = path.read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS")) + 1
    data = np.array([[float(v) for v in line.split()] for line in lines[start:] if line.strip()])
    data = data[np.argsort(data[:, 0])]
    return data[:, 1:4], np.linalg.norm(data[:, 4:7], axis=1)
