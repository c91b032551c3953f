"""Check: every case's restitution and friction, from its spec through the generated
in.liggghts to what LIGGGHTS does with them, for every pair the spec lists.

The binary-collision checks (harness/verification/collision.py) measure Müller's and
Link's particle with contact lines written by the verification code. Here every case
under cases/ is taken as a user runs it: its first smoke run is turned into the run
folder's in.liggghts by the same functions as `harness generate`
(harness/run_folder/generate.py, liggghts_input.py), and that file's contact lines
(the property/global matrices, pair_style, timestep and the floor's wall/gran fix)
are run verbatim in LIGGGHTS on two spheres of the spec's types, or one sphere and the
floor. Per type pair of the spec:

- head-on impact: restitution = separation / approach normal velocity, against the
  spec pair's `restitution` (the linear spring-dashpot without force limiting gives it
  exactly; report eq. 2);
- oblique impact in gross sliding (v_t = 5 v_n, above (7/2) mu (1+e) v_n for every
  case): the tangential impulse over the pair's effective mass against Coulomb's
  mu (1 + e) v_n with the spec pair's mu and e (the impulse J_t = mu J_n of a contact
  that slides throughout; e.g. Brach, "Mechanical Impact Dynamics", 1991, ch. 4).

- oblique impact in the sticking regime (v_t = 0.3 (7/2) mu (1+e) v_n): Coulomb
  friction stops the slip of the contact point before the contact ends, so the
  tangential impulse is the one that stops it, J_t = (2/7) m_eff v_t (slip change per
  unit impulse 1/m_i + 1/m_j + r_i^2/I_i + r_j^2/I_j = (7/2)/m_eff for solid spheres,
  I = m d^2/10; the sphere leaves a wall rolling at 5/7 of v_t; Brach 1991, ch. 4),
  whatever mu is: this is the regime of the enduring contacts of a dense bed.

The references are the spec's own numbers and these two closed forms; nothing of the
generator's arithmetic (k_n, gamma_n from e and m_eff) is repeated on the reference side,
so a generator that gets a pair's damping, mass or friction wrong fails here.
"""

from __future__ import annotations

import math
import re
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from harness.run_folder.generate import run_folder_options, tier_runs
from harness.run_folder.liggghts_input import liggghts_script
from harness.spec.case_spec import case_names, cases_dir_from_env
from harness.spec.seeding import Bed
from harness.verification.collision import contact_interval
from harness.verification.liggghts import GRANULAR_PREAMBLE, run_liggghts
from harness.verification.result import CheckResult, compare

RESTITUTION_TOL = 0.01  # relative, as the binary-collision check
FRICTION_TOL = 0.02
NORMAL_SPEED = 0.5  # m/s, relative normal approach speed (a fluidized-bed collision speed)
SLIDING_RATIO = 5.0  # v_t / v_n of the oblique impact
STICKING_MARGIN = 0.3  # v_t / ((7/2) mu (1+e) v_n) of the sticking impact
STICKING_TOL = 0.03
TIER = "smoke"
CONTACT_LINE = re.compile(r"^(fix m_\w+\s+all property/global .*|pair_style .*|pair_coeff .*|timestep .*)$")
FLOOR_LINE = re.compile(r"^fix \S+ all wall/gran .* yplane 0\.0$")


@dataclass(frozen=True)
class Sphere:
    type_id: int
    diameter: float
    density: float

    @property
    def mass(self) -> float:
        return self.density * math.pi / 6.0 * self.diameter**3


@dataclass(frozen=True)
class Pair:
    """One `contact.pairs` entry of a spec; `other` None is the wall."""

    case: str
    sphere: Sphere
    other: Sphere | None
    restitution: float
    friction: float

    @property
    def label(self) -> str:
        j = "wall" if self.other is None else str(self.other.type_id)
        return f"{self.case}_{self.sphere.type_id}-{j}"

    @property
    def effective_mass(self) -> float:
        m = self.sphere.mass
        return m if self.other is None else m * self.other.mass / (m + self.other.mass)


@dataclass(frozen=True)
class GeneratedContacts:
    """The contact lines of a case's generated in.liggghts, and its types' count."""

    case: str
    n_types: int
    lines: tuple[str, ...]
    floor: str
    dem_timestep: float
    collision_time: float
    pairs: tuple[Pair, ...]


def generated_contacts(case: str, cases_dir: Path | None = None) -> GeneratedContacts:
    """The first smoke run of `case` made into in.liggghts text exactly as `harness
    generate` writes it (the bed only fills particles.data: one sphere stands in)."""
    spec_file, run = tier_runs(TIER, case, cases_dir)[0]
    spec = run.spec
    p = spec.particles[0]
    bed = Bed(np.array([[0.5 * run.Lx, 0.5 * run.Ly, 0.5 * run.Lz]]), np.array([p.diameter]),
              np.array([p.density]), np.array([1]))
    options = run_folder_options(run, spec_file, 1, bed)
    text = liggghts_script(options, options.dem)
    script = text.splitlines()
    lines = tuple(line for line in script if CONTACT_LINE.match(line))
    floors = [line for line in script if FLOOR_LINE.match(line)]
    if len(floors) != 1 or not any(line.startswith("timestep") for line in lines):
        raise ValueError(f"{case}: generated in.liggghts has no single floor wall or no timestep:\n{text}")
    timestep = float(next(line for line in lines if line.startswith("timestep")).split()[1])
    spheres = [Sphere(k + 1, q.diameter, q.density) for k, q in enumerate(spec.particles)]
    pairs = tuple(
        Pair(case, spheres[int(a) - 1], None if b == "wall" else spheres[int(b) - 1], pair.restitution, pair.friction)
        for pair in spec.contact.pairs
        for a, b in [sorted(pair.types, key=lambda t: (t == "wall", str(t)))]
    )
    return GeneratedContacts(case, len(spheres), lines, floors[0], timestep, spec.contact.collision_time, pairs)


def _script(c: GeneratedContacts, pair: Pair, v_t: float, duration: float) -> tuple[str, int]:
    """`duration`: the pair's contact duration (measured head-on), so that an oblique
    pair's centres line up halfway through the contact and the normal turns
    symmetrically (+-atan(v_t duration / 2 (r_i + r_j))), as in collision.py."""
    s = pair.sphere
    o = pair.other
    d_max = max(s.diameter, o.diameter if o else 0.0)
    gap = 0.25 * d_max
    flight = int(math.ceil(gap / NORMAL_SPEED / c.dem_timestep))
    steps = 2 * flight + int(math.ceil(4.0 * max(duration, c.collision_time) / c.dem_timestep))  # approach, contact, leave
    travel = v_t * steps * c.dem_timestep
    reach = 4.0 * d_max + travel
    vn = NORMAL_SPEED
    if o is None:
        atoms = f"create_atoms {s.type_id} single 0 {0.5 * s.diameter + gap:.10g} 0 units box\n"
        atoms += f"set atom 1 diameter {s.diameter:.10g} density {s.density:.10g}\n"
        motion = f"velocity all set {v_t:.10g} {-vn:.10g} 0 units box\n"
        walls = c.floor + "\n"
        probes = (f"variable gap equal y[1]-{0.5 * s.diameter:.10g}\n"
                  "variable un equal -vy[1]\nvariable ut equal vx[1]\n"
                  "variable nx equal 0.0\nvariable ny equal 1.0\n"
                  "variable fx equal fx[1]\nvariable fy equal fy[1]\n")
        region = f"{-reach:.10g} {reach:.10g} {-d_max:.10g} {4.0 * d_max:.10g} {-2.0 * d_max:.10g} {2.0 * d_max:.10g}"
    else:
        # centre-of-mass frame; along x the spheres approach, along y they pass each
        # other, centres aligned (the normal along x) halfway through the contact
        m_total = s.mass + o.mass
        a_s, a_o = o.mass / m_total, s.mass / m_total
        offset = v_t * (gap / vn + 0.5 * duration)
        atoms = (f"create_atoms {s.type_id} single {-(0.5 * s.diameter + 0.5 * gap):.10g} {-a_s * offset:.10g} 0 units box\n"
                 f"create_atoms {o.type_id} single {0.5 * o.diameter + 0.5 * gap:.10g} {a_o * offset:.10g} 0 units box\n"
                 f"set atom 1 diameter {s.diameter:.10g} density {s.density:.10g}\n"
                 f"set atom 2 diameter {o.diameter:.10g} density {o.density:.10g}\n")
        motion = ("group first id 1\ngroup second id 2\n"
                  f"velocity first set {a_s * vn:.10g} {a_s * v_t:.10g} 0 units box\n"
                  f"velocity second set {-a_o * vn:.10g} {-a_o * v_t:.10g} 0 units box\n")
        walls = ""
        r_sum = 0.5 * (s.diameter + o.diameter)
        probes = (f"variable gap equal sqrt((x[2]-x[1])^2+(y[2]-y[1])^2+(z[2]-z[1])^2)-{r_sum:.10g}\n"
                  "variable un equal vx[1]-vx[2]\nvariable ut equal vy[1]-vy[2]\n"
                  "variable nx equal x[2]-x[1]\nvariable ny equal y[2]-y[1]\n"
                  "variable fx equal fx[1]\nvariable fy equal fy[1]\n")
        region = f"{-4.0 * d_max:.10g} {4.0 * d_max:.10g} {-reach:.10g} {reach:.10g} {-2.0 * d_max:.10g} {2.0 * d_max:.10g}"
    if 1 not in (s.type_id, o.type_id if o else s.type_id):
        # LIGGGHTS refuses a granular run without type 1 atoms: a spectator far away
        # (its own size and density: LIGGGHTS's default diameter is 1 m)
        spectator = 2 if o is None else 3
        atoms += (f"create_atoms 1 single {-3.0 * d_max:.10g} {3.0 * d_max:.10g} {1.5 * d_max:.10g} units box\n"
                  f"set atom {spectator} diameter {0.5 * d_max:.10g} density {s.density:.10g}\n")
    contact = "\n".join(c.lines)
    return f"""# {pair.label}: contact lines of the generated in.liggghts ({TIER} tier), v_n {vn:g} m/s, v_t {v_t:g} m/s
# written by harness.verification.case_contacts
{GRANULAR_PREAMBLE}region domain block {region} units box
create_box {c.n_types + 1} domain
neighbor {0.2 * d_max:.10g} bin
neigh_modify delay 0
{contact}
{walls}{atoms}{motion}fix integrate all nve/sphere
{probes}variable step equal step
fix out all print 1 "${{step}} ${{gap}} ${{un}} ${{ut}} ${{nx}} ${{ny}} ${{fx}} ${{fy}}" file impact.txt screen no title none
run {steps}
""", steps


@dataclass(frozen=True)
class ImpactMeasurement:
    restitution: float  # separation / approach normal velocity
    tangential_change: float  # tangential impulse on the first sphere / m_eff, m/s
    duration: float  # s, overlap > 0 (linear interpolation of the zero crossings)


def measure(c: GeneratedContacts, pair: Pair, v_t: float, workdir: Path, duration: float | None = None) -> ImpactMeasurement:
    workdir.mkdir(parents=True, exist_ok=True)
    script, _ = _script(c, pair, v_t, duration or c.collision_time)
    (workdir / "in.impact").write_text(script)
    run_liggghts(workdir / "in.impact", workdir, timeout_s=300)
    data = np.loadtxt(workdir / "impact.txt")
    gap, un, _, nx, ny, fx, fy = (data[:, k] for k in range(1, 8))
    if not (gap[0] > 0 and gap[-1] > 0 and np.any(gap < 0)):
        raise ValueError(f"{pair.label}: the contact was not resolved from free flight to free flight")
    # tangent of the contact in the xy plane (normal n from the first sphere to the
    # second, or the floor's +y): the force along it is friction only
    length = np.hypot(nx, ny)
    tangential_force = (-ny * fx + nx * fy) / length
    impulse = abs(float(np.sum(tangential_force)) * c.dem_timestep)
    t_start, t_end = contact_interval(data[:, 0] * c.dem_timestep, gap)
    return ImpactMeasurement(float(-un[-1] / un[0]), impulse / pair.effective_mass, t_end - t_start)


def sliding_margin(pair: Pair) -> float:
    """v_t / ((7/2) mu (1 + e) v_n) > 1: the contact slides from start to end."""
    return SLIDING_RATIO / (3.5 * pair.friction * (1.0 + pair.restitution))


def sticking_speed(pair: Pair) -> float:
    return STICKING_MARGIN * 3.5 * pair.friction * (1.0 + pair.restitution) * NORMAL_SPEED


def check_case_contacts(workdir: Path | None = None, cases: list[str] | None = None) -> list[CheckResult]:
    results: list[CheckResult] = []
    with tempfile.TemporaryDirectory(prefix="verify_case_contacts_") as tmp:
        root = workdir or Path(tmp)
        for case in cases or case_names(cases_dir_from_env()):
            c = generated_contacts(case)
            for pair in c.pairs:
                head_on = measure(c, pair, 0.0, root / f"{pair.label}_head_on")
                results.append(compare(
                    f"case_contact_{pair.label}_restitution", head_on.restitution, pair.restitution,
                    RESTITUTION_TOL, "-",
                    detail=f"generated in.liggghts, head-on at {NORMAL_SPEED:g} m/s: separation/approach vs the "
                    f"spec's restitution; deviation {100 * (head_on.restitution / pair.restitution - 1):+.3f}%",
                ))
                if sliding_margin(pair) <= 1.0:
                    raise ValueError(f"{pair.label}: v_t = {SLIDING_RATIO:g} v_n does not slide throughout")
                oblique = measure(c, pair, SLIDING_RATIO * NORMAL_SPEED, root / f"{pair.label}_oblique",
                                  duration=head_on.duration)
                coulomb = pair.friction * (1.0 + pair.restitution) * NORMAL_SPEED
                results.append(compare(
                    f"case_contact_{pair.label}_friction", oblique.tangential_change, coulomb, FRICTION_TOL, "m/s",
                    detail=f"generated in.liggghts, v_t = {SLIDING_RATIO:g} v_n (sliding margin "
                    f"{sliding_margin(pair):.2f}): tangential impulse/m_eff vs mu (1+e) v_n with the spec's "
                    f"mu {pair.friction:g}; deviation {100 * (oblique.tangential_change / coulomb - 1):+.3f}%",
                ))
                v_stick = sticking_speed(pair)
                sticking = measure(c, pair, v_stick, root / f"{pair.label}_sticking", duration=head_on.duration)
                stopped = 2.0 / 7.0 * v_stick
                results.append(compare(
                    f"case_contact_{pair.label}_sticking", sticking.tangential_change, stopped, STICKING_TOL, "m/s",
                    detail=f"generated in.liggghts, v_t = {v_stick:.4g} m/s (sliding margin {STICKING_MARGIN:g}): "
                    "tangential impulse/m_eff vs (2/7) v_t, the impulse that stops the contact point's slip; "
                    f"deviation {100 * (sticking.tangential_change / stopped - 1):+.3f}%",
                ))
    return results
