"""Running the Debian `liggghts` binary on an input script, and the contact
property block of contracts/RUN_FOLDER.md (harness.spec.contact_lines: hooke/stiffness with
relative damping, Coulomb sliding through `tangential no_history`) that both the
DEM-only checks and the verification run-folder writer use."""

from __future__ import annotations

import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from harness.spec import contact_lines, particle_physics
from harness.toolchain_env import foam_environment


class LiggghtsError(RuntimeError):
    """LIGGGHTS failed; the message carries the end of its log."""


@dataclass(frozen=True)
class ParticleType:
    diameter: float
    density: float

    @property
    def mass(self) -> float:
        return particle_physics.particle_mass(self.diameter, self.density)


@dataclass(frozen=True)
class ContactSpec:
    """One k_n for all pairs (from the reference pair's tau_coll and e); eta_n per
    pair from its own effective mass (harness.spec.particle_physics, report eq. 2);
    Coulomb friction mu (harness.spec.contact_lines)."""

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
        m_eff = particle_physics.reduced_mass(reference.mass, reference.mass)
        return ContactSpec(
            particle_physics.normal_stiffness(m_eff, restitution_pp, tau_coll),
            restitution_pp, restitution_pw, friction_pp, friction_pw,
        )


# The opening of the binary-contact scripts (collision.py, case_contacts.py): granular
# atoms in a closed box, SI units (granular pair styles need newton off and ghost velocities).
GRANULAR_PREAMBLE = """\
atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
"""


def wall_fix(fix_id: str, wall_type: int, primitive: str) -> str:
    """A granular wall plane (harness.spec.contact_lines.wall_fix)."""
    return contact_lines.wall_fix(fix_id, wall_type, primitive)


def liggghts_binary() -> str:
    path = shutil.which("liggghts", path=foam_environment().get("PATH"))
    if path is None:
        raise LiggghtsError("no `liggghts` binary on PATH (Debian package liggghts; run `make setup`)")
    return path


def material_block(types: list[ParticleType], contact: ContactSpec, dem_timestep: float) -> str:
    """fix property/global lines for T particle types plus wall type T+1."""
    kn, gamma_n, cof = contact_matrices(types, contact)
    return "\n".join(contact_lines.property_lines(kn, gamma_n, dem_timestep, cof))


def contact_matrices(types: list[ParticleType], contact: ContactSpec) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """k_n, relative gamma_n and friction per type pair, (T+1) x (T+1) with wall type T+1."""
    n = len(types) + 1
    wall = n - 1
    restitution = np.full((n, n), contact.restitution_pp)
    cof = np.full((n, n), contact.friction_pp)
    restitution[wall, :] = restitution[:, wall] = contact.restitution_pw
    cof[wall, :] = cof[:, wall] = contact.friction_pw
    cof[wall, wall] = 0.0  # wall-wall never happens
    _, gamma_n = particle_physics.pair_damping([t.mass for t in types], restitution, contact.k_n)
    kn = np.full((n, n), contact.k_n)
    return kn, gamma_n, cof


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
