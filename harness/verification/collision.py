"""Check 1: binary collisions with LIGGGHTS alone (no gas, no gravity).

Two equal spheres collide head-on (and one sphere hits a wall) with the contact
model of RUN_FOLDER.md at dt = tau_coll/32. The pair distance is printed every
step; the contact starts and ends where the overlap crosses zero (linear
interpolation between steps, exact while the particles fly free), and the
restitution is the ratio of separation to approach normal velocity.
"""

from __future__ import annotations

import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from harness.verification import references as ref
from harness.verification.liggghts import ContactSpec, ParticleType, material_block, run_liggghts, wall_fix
from harness.verification.result import CheckResult, compare

RESTITUTION_TOL = 0.01
DURATION_TOL = 0.03
APPROACH_SPEED = 0.5  # m/s per particle: a fluidized-bed collision speed


@dataclass(frozen=True)
class CollisionCase:
    label: str
    particle: ParticleType
    restitution: float
    tau_coll: float = 1e-4


MULLER = CollisionCase("muller", ParticleType(1.2e-3, 1000.0), 0.95)
LINK = CollisionCase("link", ParticleType(4.04e-3, 2526.0), 0.97)


@dataclass(frozen=True)
class CollisionMeasurement:
    restitution: float
    duration: float
    dt: float


def _script(case: CollisionCase, wall: bool) -> tuple[str, int]:
    d = case.particle.diameter
    contact = ContactSpec.from_collision_time(case.particle, case.tau_coll, case.restitution, case.restitution)
    dt = case.tau_coll / 32.0
    gap = 0.25 * d  # free flight before contact: ~10 steps at 0.5 m/s... scaled below
    flight_steps = int(np.ceil(gap / (2.0 * APPROACH_SPEED) / dt))
    n_steps = 2 * flight_steps + 4 * 32 * 2  # approach, contact (wall: longer), leave
    box = 4.0 * d
    if wall:
        atoms = f"create_atoms 1 single {0.5 * d + gap:.10g} 0 0 units box\n"
        motion = f"velocity all set {-2 * APPROACH_SPEED} 0 0 units box\n"
        walls = wall_fix("wall", 2, "xplane 0.0") + "\n"
        gap_var = "variable gap equal x[1]-" + f"{0.5 * d:.10g}"
        vel = "variable u1 equal vx[1]\nvariable u2 equal 0.0"
        lo = 0.0
    else:
        atoms = (
            f"create_atoms 1 single {-(0.5 * d + 0.5 * gap):.10g} 0 0 units box\n"
            f"create_atoms 1 single {0.5 * d + 0.5 * gap:.10g} 0 0 units box\n"
        )
        motion = (
            "group a id 1\ngroup b id 2\n"
            f"velocity a set {APPROACH_SPEED} 0 0 units box\nvelocity b set {-APPROACH_SPEED} 0 0 units box\n"
        )
        walls = ""
        gap_var = f"variable gap equal x[2]-x[1]-{d:.10g}"
        vel = "variable u1 equal vx[1]\nvariable u2 equal vx[2]"
        lo = -box
    text = f"""# Binary collision check ({case.label}, {'particle-wall' if wall else 'particle-particle'}):
# written by harness.verification.collision
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region domain block {lo:.10g} {box:.10g} {-box:.10g} {box:.10g} {-box:.10g} {box:.10g} units box
create_box 2 domain
neighbor {0.2 * d:.10g} bin
neigh_modify delay 0
{material_block([case.particle], contact)}
timestep {dt:.10g}
{walls}{atoms}set type 1 diameter {d:.10g} density {case.particle.density:.10g}
{motion}fix integrate all nve/sphere
{gap_var}
{vel}
variable t equal step
fix out all print 1 "${{t}} ${{gap}} ${{u1}} ${{u2}}" file collision.txt screen no title none
run {n_steps}
"""
    return text, n_steps


def _zero_crossings(t: np.ndarray, gap: np.ndarray) -> tuple[float, float]:
    """First and last times where the gap (negative = overlap) crosses zero."""
    inside = np.flatnonzero(gap < 0.0)
    if inside.size == 0:
        raise ValueError("the particles never touched")
    i0, i1 = inside[0], inside[-1]
    if i0 == 0 or i1 == gap.size - 1:
        raise ValueError("contact not fully resolved in the printed history")
    t_start = t[i0 - 1] + (t[i0] - t[i0 - 1]) * gap[i0 - 1] / (gap[i0 - 1] - gap[i0])
    t_end = t[i1] + (t[i1 + 1] - t[i1]) * gap[i1] / (gap[i1] - gap[i1 + 1])
    return float(t_start), float(t_end)


def measure(case: CollisionCase, wall: bool, workdir: Path) -> CollisionMeasurement:
    workdir.mkdir(parents=True, exist_ok=True)
    text, _ = _script(case, wall)
    (workdir / "in.collision").write_text(text)
    run_liggghts(workdir / "in.collision", workdir, timeout_s=120)
    data = np.loadtxt(workdir / "collision.txt")
    dt = case.tau_coll / 32.0
    t = data[:, 0] * dt
    gap, u1, u2 = data[:, 1], data[:, 2], data[:, 3]
    t_start, t_end = _zero_crossings(t, gap)
    approach = u2[0] - u1[0]
    separation = u2[-1] - u1[-1]
    return CollisionMeasurement(restitution=float(-separation / approach), duration=t_end - t_start, dt=dt)


def reference_duration(case: CollisionCase, wall: bool) -> float:
    """Eq. (2) for the pair that collides: particle-particle gives tau_coll by
    construction; particle-wall has m_eff = m_i with the same k_n (RUN_FOLDER.md),
    so its duration is about sqrt(2) tau_coll."""
    contact = ContactSpec.from_collision_time(case.particle, case.tau_coll, case.restitution, case.restitution)
    m = case.particle.mass
    m_eff = m if wall else ref.effective_mass(m, m)
    eta = ref.normal_damping(m_eff, contact.k_n, case.restitution)
    return ref.collision_duration(m_eff, contact.k_n, eta)


def check_collisions(workdir: Path | None = None) -> list[CheckResult]:
    results: list[CheckResult] = []
    with tempfile.TemporaryDirectory(prefix="verify_collision_") as tmp:
        root = workdir or Path(tmp)
        for case in (MULLER, LINK):
            for wall in (False, True):
                pair = "wall" if wall else "pair"
                m = measure(case, wall, root / f"{case.label}_{pair}")
                tau_ref = reference_duration(case, wall)
                note = "limitForce on: normal force clipped at 0 near contact end"
                results.append(
                    compare(
                        f"collision_{pair}_{case.label}_restitution", m.restitution, case.restitution,
                        RESTITUTION_TOL, "-",
                        detail=f"separation/approach normal velocity, {note}; "
                        f"deviation {100 * (m.restitution / case.restitution - 1):+.3f}%",
                    )
                )
                results.append(
                    compare(
                        f"collision_{pair}_{case.label}_duration", m.duration, tau_ref, DURATION_TOL, "s",
                        detail=f"overlap > 0 interval at dt = tau_coll/32 = {m.dt:.4g} s"
                        + (" (wall: eq. 2 with m_eff = m_p, same k_n)" if wall else "")
                        + f"; deviation {100 * (m.duration / tau_ref - 1):+.3f}%",
                    )
                )
    return results
