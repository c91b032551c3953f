"""Check 1: binary collisions with LIGGGHTS alone (no gas, no gravity).

Head-on: two equal spheres collide (and one sphere hits a wall) with the contact
lines of contracts/RUN_FOLDER.md (harness.spec.contact_lines) at dt = collision_time/dem_substeps.
The distance is printed every step; the contact starts and ends where the overlap
crosses zero (linear interpolation between steps, exact while the particles fly
free), and the restitution is the ratio of separation to approach normal velocity.
The duration is compared with the case spec's input `collision_time` (pair) and
with eq. 2 rescaled from it to the wall contact's effective mass (wall).

Oblique: the same impacts with a tangential velocity v_t = 1, 2, 5 v_n, in the
gross-sliding regime v_t > (7/2) mu (1 + e) v_n, where Coulomb friction acts for the
whole contact: the tangential impulse is J_t = mu J_n = mu (1 + e) m_eff v_n, so the
centre-of-mass tangential velocity changes by mu (1 + e) v_n (wall; for a pair the
relative velocity, reduced mass m_eff = m/2) and each sphere spins up by
J_t r_c / I with I = m d^2/10.
"""

from __future__ import annotations

import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from harness.spec.case_spec import cases_dir_from_env, spec_path
from harness.spec.loader import load_spec
from harness.verification import references as ref
from harness.verification.liggghts import (GRANULAR_PREAMBLE, ContactSpec, ParticleType, material_block, run_liggghts,
                                          wall_fix)
from harness.verification.result import CheckResult, compare

RESTITUTION_TOL = 0.01
DURATION_TOL = 0.03
OBLIQUE_TOL = 0.02
APPROACH_SPEED = 0.5  # m/s per particle: a fluidized-bed collision speed
OBLIQUE_NORMAL_SPEED = 0.5  # m/s, relative normal approach speed of the oblique impacts
OBLIQUE_RATIOS = (1.0, 2.0, 5.0)  # v_t / v_n


@dataclass(frozen=True)
class CollisionCase:
    """A case's particle and contact inputs, as its spec states them."""

    label: str
    particle: ParticleType
    restitution_pp: float
    restitution_pw: float
    friction_pp: float
    friction_pw: float
    collision_time: float  # the spec's input: duration of a particle-particle contact
    dem_substeps: int

    @property
    def dt(self) -> float:
        return self.collision_time / self.dem_substeps

    def contact(self) -> ContactSpec:
        return ContactSpec.from_collision_time(
            self.particle, self.collision_time, self.restitution_pp, self.restitution_pw,
            self.friction_pp, self.friction_pw,
        )


def case_from_spec(name: str, cases_dir: Path | None = None) -> CollisionCase:
    """Particle type 1 of cases/<name>/spec.yaml with its [1, 1] and [1, wall] pairs."""
    spec = load_spec(spec_path(name, cases_dir or cases_dir_from_env()))
    p = spec.particles[0]
    pairs = {tuple(pair.types): pair for pair in spec.contact.pairs}
    pp, pw = pairs[(1, 1)], pairs.get((1, "wall")) or pairs[("wall", 1)]
    return CollisionCase(
        name, ParticleType(p.diameter, p.density), pp.restitution, pw.restitution, pp.friction, pw.friction,
        spec.contact.collision_time, spec.contact.dem_substeps,
    )


@dataclass(frozen=True)
class Impact:
    """Relative normal approach speed v_n and relative tangential speed v_t (m/s)."""

    wall: bool
    v_n: float
    v_t: float = 0.0


@dataclass(frozen=True)
class CollisionMeasurement:
    restitution: float
    duration: float
    dt: float
    tangential_change: float  # tangential impulse on the sphere / m_eff, m/s
    spin: float  # |omega_z| after the impact (pair: mean of both spheres), rad/s


def _script(case: CollisionCase, impact: Impact) -> str:
    d = case.particle.diameter
    r = 0.5 * d
    dt = case.dt
    gap = 0.25 * d  # free flight before contact
    flight_steps = int(np.ceil(gap / impact.v_n / dt))
    n_steps = 2 * flight_steps + 8 * case.dem_substeps  # approach, contact (wall: longer), leave
    # the box holds the tangential travel of the whole run
    travel = impact.v_t * n_steps * dt
    box = 4.0 * d + travel
    vn, vt = impact.v_n, impact.v_t
    if impact.wall:
        atoms = f"create_atoms 1 single {r + gap:.10g} 0 0 units box\n"
        motion = f"velocity all set {-vn:.10g} {vt:.10g} 0 units box\n"
        walls = wall_fix("wall", 2, "xplane 0.0") + "\n"
        gap_var = f"variable gap equal x[1]-{r:.10g}"
        out = "variable u1 equal vx[1]\nvariable u2 equal 0.0\nvariable w1 equal omegaz[1]\nvariable w2 equal 0.0\n"
        out += "variable nx equal 1.0\nvariable ny equal 0.0"
        lo = 0.0
    else:
        # centres aligned along x at mid-contact: the normal turns by
        # +-atan(v_t tau / 2d) during the contact, symmetrically about x
        y0 = 0.5 * vt * (gap / vn + 0.5 * reference_duration(case, wall=False))
        atoms = (
            f"create_atoms 1 single {-(r + 0.5 * gap):.10g} {-y0:.10g} 0 units box\n"
            f"create_atoms 1 single {r + 0.5 * gap:.10g} {y0:.10g} 0 units box\n"
        )
        motion = (
            "group a id 1\ngroup b id 2\n"
            f"velocity a set {0.5 * vn:.10g} {0.5 * vt:.10g} 0 units box\n"
            f"velocity b set {-0.5 * vn:.10g} {-0.5 * vt:.10g} 0 units box\n"
        )
        walls = ""
        gap_var = f"variable gap equal sqrt((x[2]-x[1])^2+(y[2]-y[1])^2+(z[2]-z[1])^2)-{d:.10g}"
        out = "variable u1 equal vx[1]\nvariable u2 equal vx[2]\nvariable w1 equal omegaz[1]\nvariable w2 equal omegaz[2]\n"
        out += "variable nx equal x[2]-x[1]\nvariable ny equal y[2]-y[1]"
        lo = -4.0 * d
    kind = "particle-wall" if impact.wall else "particle-particle"
    return f"""# Binary collision check ({case.label}, {kind}, v_n {vn:g} m/s, v_t {vt:g} m/s):
# written by harness.verification.collision
{GRANULAR_PREAMBLE}region domain block {lo:.10g} {4.0 * d:.10g} {-box:.10g} {box:.10g} {-4.0 * d:.10g} {4.0 * d:.10g} units box
create_box 2 domain
neighbor {0.2 * d:.10g} bin
neigh_modify delay 0
{material_block([case.particle], case.contact(), dt)}
timestep {dt:.10g}
{walls}{atoms}set type 1 diameter {d:.10g} density {case.particle.density:.10g}
{motion}fix integrate all nve/sphere
{gap_var}
{out}
variable fx equal fx[1]
variable fy equal fy[1]
variable t equal step
fix out all print 1 "${{t}} ${{gap}} ${{u1}} ${{u2}} ${{w1}} ${{w2}} ${{nx}} ${{ny}} ${{fx}} ${{fy}}" file collision.txt screen no title none
run {n_steps}
"""


def contact_interval(t: np.ndarray, gap: np.ndarray) -> tuple[float, float]:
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


def measure(case: CollisionCase, impact: Impact, workdir: Path) -> CollisionMeasurement:
    workdir.mkdir(parents=True, exist_ok=True)
    (workdir / "in.collision").write_text(_script(case, impact))
    run_liggghts(workdir / "in.collision", workdir, timeout_s=120)
    data = np.loadtxt(workdir / "collision.txt")
    t = data[:, 0] * case.dt
    gap, u1, u2, w1, w2, nx, ny, fx, fy = (data[:, k] for k in range(1, 10))
    t_start, t_end = contact_interval(t, gap)
    approach = u2[0] - u1[0]
    separation = u2[-1] - u1[-1]
    spins = [abs(w1[-1])] if impact.wall else [abs(w1[-1]), abs(w2[-1])]
    # Tangential impulse on sphere 1: its force projected on the contact tangent at
    # each step (for a pair the normal turns while the spheres slide past each
    # other, and the normal force's share along the initial tangent is not friction).
    length = np.hypot(nx, ny)
    tangential_force = (-ny * fx + nx * fy) / length
    _, m_eff = _pair_masses(case, impact.wall)
    return CollisionMeasurement(
        restitution=float(-separation / approach), duration=t_end - t_start, dt=case.dt,
        tangential_change=float(-np.sum(tangential_force) * case.dt / m_eff), spin=float(np.mean(spins)),
    )


def _pair_masses(case: CollisionCase, wall: bool) -> tuple[float, float]:
    m = case.particle.mass
    return m, (m if wall else ref.effective_mass(m, m))


def reference_duration(case: CollisionCase, wall: bool) -> float:
    """From the spec's input collision_time tau (the particle-particle duration):
    with one k_n for all pairs (contracts/RUN_FOLDER.md), eq. 2 gives the wall contact
    tau_w = tau sqrt(m_w/m_pp) sqrt((pi^2 + ln^2 e_pw)/(pi^2 + ln^2 e_pp)),
    m_w = m_p, m_pp = m_p/2: about sqrt(2) tau."""
    if not wall:
        return case.collision_time
    m, m_eff = _pair_masses(case, wall)
    m_pp = ref.effective_mass(m, m)
    ln_pp, ln_pw = math.log(case.restitution_pp), math.log(case.restitution_pw)
    return case.collision_time * math.sqrt(m_eff / m_pp) * math.sqrt((math.pi**2 + ln_pw**2) / (math.pi**2 + ln_pp**2))


def sliding_margin(case: CollisionCase, impact: Impact) -> float:
    """v_t / ((7/2) mu (1 + e) v_n): > 1 for gross sliding through the whole contact
    (the slip change per unit impulse is (7/2)/m_eff for two spheres, or a sphere and
    a wall, with I = m d^2/10)."""
    mu = case.friction_pw if impact.wall else case.friction_pp
    e = case.restitution_pw if impact.wall else case.restitution_pp
    return impact.v_t / (3.5 * mu * (1.0 + e) * impact.v_n)


def reference_tangential_change(case: CollisionCase, impact: Impact) -> float:
    """Coulomb impulse over m_eff: Delta v_t = mu (1 + e) v_n (gross sliding only)."""
    if sliding_margin(case, impact) <= 1.0:
        raise ValueError(f"v_t/v_n = {impact.v_t / impact.v_n:g} sticks before the end of the contact: not gross sliding")
    mu = case.friction_pw if impact.wall else case.friction_pp
    e = case.restitution_pw if impact.wall else case.restitution_pp
    return mu * (1.0 + e) * impact.v_n


def reference_spin(case: CollisionCase, impact: Impact) -> tuple[float, float]:
    """omega = J_t r_c / I, I = m d^2/10, J_t = m_eff Delta v_t; returns (omega,
    lever correction). LIGGGHTS applies the friction torque at the contact radius
    r_c = r - delta/2 (its default surface model): averaged over the half-sine normal
    force, integral F (r - delta/2) dt = J r (1 - pi delta_max/(8 r)), with
    delta_max = v_n tau_c/pi for the contact's duration tau_c."""
    m, m_eff = _pair_masses(case, impact.wall)
    d = case.particle.diameter
    r = 0.5 * d
    impulse = m_eff * reference_tangential_change(case, impact)
    delta_max = impact.v_n * reference_duration(case, impact.wall) / math.pi
    correction = math.pi * delta_max / (8.0 * r)
    return impulse * r / (m * d**2 / 10.0) * (1.0 - correction), correction


def check_collisions(workdir: Path | None = None) -> list[CheckResult]:
    results: list[CheckResult] = []
    with tempfile.TemporaryDirectory(prefix="verify_collision_") as tmp:
        root = workdir or Path(tmp)
        for case in (case_from_spec("muller"), case_from_spec("link")):
            for wall in (False, True):
                pair = "wall" if wall else "pair"
                m = measure(case, Impact(wall, 2.0 * APPROACH_SPEED), root / f"{case.label}_{pair}")
                e_ref = case.restitution_pw if wall else case.restitution_pp
                tau_ref = reference_duration(case, wall)
                results.append(
                    compare(
                        f"collision_{pair}_{case.label}_restitution", m.restitution, e_ref,
                        RESTITUTION_TOL, "-",
                        detail="separation/approach normal velocity, linear spring-dashpot without force "
                        f"limiting; deviation {100 * (m.restitution / e_ref - 1):+.3f}%",
                    )
                )
                results.append(
                    compare(
                        f"collision_{pair}_{case.label}_duration", m.duration, tau_ref, DURATION_TOL, "s",
                        detail=f"overlap > 0 interval at dt = {m.dt:.4g} s vs the spec's collision_time "
                        f"{case.collision_time:.4g} s"
                        + (" rescaled to the wall contact (m_eff = m_p, same k_n)" if wall else "")
                        + f"; deviation {100 * (m.duration / tau_ref - 1):+.3f}%",
                    )
                )
    return results


def check_oblique_impacts(workdir: Path | None = None) -> list[CheckResult]:
    """Muller's particle (cases/muller/spec.yaml): wall and pair impacts at v_t/v_n = 1, 2, 5."""
    results: list[CheckResult] = []
    case = case_from_spec("muller")
    with tempfile.TemporaryDirectory(prefix="verify_oblique_") as tmp:
        root = workdir or Path(tmp)
        for wall in (True, False):
            pair = "wall" if wall else "pair"
            for ratio in OBLIQUE_RATIOS:
                impact = Impact(wall, OBLIQUE_NORMAL_SPEED, ratio * OBLIQUE_NORMAL_SPEED)
                m = measure(case, impact, root / f"oblique_{pair}_{ratio:g}")
                dvt = reference_tangential_change(case, impact)
                spin, correction = reference_spin(case, impact)
                regime = (f"v_n {impact.v_n:g} m/s, v_t {impact.v_t:g} m/s, gross sliding margin "
                          f"v_t/(3.5 mu (1+e) v_n) = {sliding_margin(case, impact):.2f}")
                label = f"oblique_{pair}_{case.label}_vt{ratio:g}vn"
                results.append(
                    compare(
                        f"{label}_tangential_velocity", m.tangential_change, dvt, OBLIQUE_TOL, "m/s",
                        detail=("centre-of-mass" if wall else "relative (reduced mass m/2)")
                        + " tangential velocity change from the tangential impulse (force along the contact "
                        f"tangent) vs mu (1+e) v_n; {regime}; "
                        f"deviation {100 * (m.tangential_change / dvt - 1):+.3f}%",
                    )
                )
                results.append(
                    compare(
                        f"{label}_spin", m.spin, spin, OBLIQUE_TOL, "rad/s",
                        detail=("" if wall else "mean |omega| of both spheres; ")
                        + f"J_t r / I, I = m d^2/10, contact radius r - delta/2 ({100 * correction:.2f}% lever "
                        f"correction); deviation {100 * (m.spin / spin - 1):+.3f}%",
                    )
                )
    return results
