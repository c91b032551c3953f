"""Running the Debian `liggghts` binary on an input script, and the contact
property block of RUN_FOLDER.md (hooke/stiffness, no_history, absolute damping,
limitForce) that both the DEM-only checks and the run-folder writer use."""

from __future__ import annotations

import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

from harness.foam import foam_environment
from harness.verification import references as ref

CONTACT_MODEL = "hooke/stiffness tangential no_history absolute_damping on limitForce on"


class LiggghtsError(RuntimeError):
    """LIGGGHTS failed; the message carries the end of its log."""


@dataclass(frozen=True)
class ParticleType:
    diameter: float
    density: float

    @property
    def mass(self) -> float:
        return ref.sphere_mass(self.diameter, self.density)


@dataclass(frozen=True)
class ContactSpec:
    """One k_n for all pairs (from the reference pair's tau_coll and e); eta_n per
    pair from its own effective mass; k_t/k_n = eta_t/eta_n = 0.9 (report ch. 2)."""

    k_n: float
    restitution_pp: float
    restitution_pw: float
    friction_pp: float
    friction_pw: float

    @staticmethod
    def from_collision_time(
        reference: ParticleType, tau_coll: float, restitution_pp: float,
        restitution_pw: float, friction_pp: float = 0.1, friction_pw: float = 0.1,
    ) -> "ContactSpec":
        m_eff = ref.effective_mass(reference.mass, reference.mass)
        return ContactSpec(
            ref.spring_stiffness(m_eff, tau_coll, restitution_pp),
            restitution_pp, restitution_pw, friction_pp, friction_pw,
        )


def wall_fix(fix_id: str, wall_type: int, primitive: str) -> str:
    """A granular wall plane. LIGGGHTS 3.8 reads the model keywords
    (absolute_damping, limitForce) only AFTER the primitive: in the order of
    RUN_FOLDER.md's sketch it stops with "Unknown argument ... 'primitive'"."""
    return (
        f"fix {fix_id} all wall/gran model hooke/stiffness tangential no_history "
        f"primitive type {wall_type} {primitive} absolute_damping on limitForce on"
    )


def liggghts_binary() -> str:
    path = shutil.which("liggghts", path=foam_environment().get("PATH"))
    if path is None:
        raise LiggghtsError("no `liggghts` binary on PATH (Debian package liggghts; run `make setup`)")
    return path


def material_block(types: list[ParticleType], contact: ContactSpec) -> str:
    """fix property/global lines for T particle types plus wall type T+1."""
    n = len(types) + 1
    kn, kt, gn, gt, cof = [], [], [], [], []
    for i in range(n):
        for j in range(n):
            wall = i == len(types) or j == len(types)
            if i == len(types) and j == len(types):
                m_eff = types[0].mass  # wall-wall never happens; any finite value
            elif wall:
                m_eff = types[min(i, j)].mass
            else:
                m_eff = ref.effective_mass(types[i].mass, types[j].mass)
            e = contact.restitution_pw if wall else contact.restitution_pp
            eta = ref.normal_damping(m_eff, contact.k_n, e)
            kn.append(contact.k_n)
            kt.append(0.9 * contact.k_n)
            gn.append(eta)
            gt.append(0.9 * eta)
            cof.append(contact.friction_pw if wall else contact.friction_pp)

    def line(fix_id: str, prop: str, values: list[float]) -> str:
        return f"fix {fix_id} all property/global {prop} peratomtypepair {n} " + " ".join(
            f"{v:.10g}" for v in values
        )

    return "\n".join(
        [
            line("m_kn", "kn", kn),
            line("m_kt", "kt", kt),
            line("m_gn", "gamman_abs", gn),
            line("m_gt", "gammat_abs", gt),
            line("m_cof", "coefficientFriction", cof),
            f"pair_style gran model {CONTACT_MODEL}",
            "pair_coeff * *",
        ]
    )


def run_liggghts(script: Path, cwd: Path, timeout_s: float = 600.0, np: int = 1) -> str:
    """Run `liggghts -in script` in cwd (under mpirun when np > 1); return the log text."""
    cmd = [liggghts_binary(), "-in", script.name, "-log", "log.liggghts", "-echo", "none", "-screen", "none"]
    if np > 1:
        cmd = ["mpirun", "-np", str(np), *cmd]
    proc = subprocess.run(
        cmd, cwd=cwd, env=foam_environment(), capture_output=True, text=True, timeout=timeout_s, check=False
    )
    log_path = cwd / "log.liggghts"
    log = log_path.read_text(errors="replace") if log_path.exists() else ""
    if proc.returncode != 0 or "ERROR" in log:
        tail = (log + proc.stdout + proc.stderr)[-3000:]
        raise LiggghtsError(f"liggghts failed in {cwd} (exit {proc.returncode}):\n{tail}")
    return log
