"""The LIGGGHTS contact lines that every writer uses (run folders, verification
beds, the benchmark bed, the solver test fixture): one place, so that they cannot
drift apart (law and limits: coupling/README.md, "Contacts"; form: contracts/RUN_FOLDER.md).

Normal: linear spring-dashpot (report eq. 2), `hooke/stiffness` with relative
damping: LIGGGHTS multiplies `gamman` by the pair's m_eff (a wall: m_eff = m_i),
which is constant per type pair, so the per-pair eta_n = m_eff gamman is the same
as with `absolute_damping on` (the former form). No `limitForce`: the
attractive end of the dashpot is kept, as in MFIX-Exa and in the restitution
formula of eq. 2.

Tangential: Coulomb sliding, F_t = -mu |F_n| t (report ch. 2: "the history term is
neglected leaving only Coulomb friction"). LIGGGHTS `tangential no_history` applies
F_t = -min(mu |F_n|, gamma_t |v_t|) t; gamma_t = m_t / dt_DEM, the dashpot that stops
the slip of an isolated contact in exactly one DEM step, with m_t = (2/7) m_eff the
tangential effective mass of two spheres including rotation (slip change per unit
impulse 1/m_i + 1/m_j + r_i^2/I_i + r_j^2/I_j = (7/2)/m_eff for I = m d^2/10).
Whenever the slip cannot be stopped within one step the Coulomb branch acts; when it
can, the slip is stopped (sticking), as Coulomb's law asks. Above 2 m_t/dt_DEM the
dashpot would overshoot and grow.
"""

from __future__ import annotations

import numpy as np

MODEL = "model hooke/stiffness tangential no_history"
# Relative damping (absolute_damping off) and no limitForce are LIGGGHTS's defaults
# for hooke/stiffness: nothing follows the model keywords.
TANGENTIAL_MASS_FRACTION = 2.0 / 7.0  # m_t / m_eff for two solid spheres


def tangential_damping(dem_timestep: float) -> float:
    """Relative gammat (1/s): gamma_t / m_eff = (2/7) / dt_DEM (module docstring)."""
    return TANGENTIAL_MASS_FRACTION / dem_timestep


def _matrix(values: np.ndarray) -> str:
    return " ".join(f"{v:.10g}" for v in np.asarray(values, dtype=float).ravel())


def property_lines(k_n: np.ndarray, gamma_n: np.ndarray, dem_timestep: float, friction: np.ndarray) -> list[str]:
    """fix property/global lines for (T+1) x (T+1) type-pair matrices (wall = T+1).

    gamma_n is the relative normal damping eta_n / m_eff (1/s). kt is written as 0:
    hooke/stiffness's property registry requires it (the run stops without it) but
    `tangential no_history` never uses it (no tangential spring)."""
    n = np.asarray(k_n).shape[0]
    k_t = np.zeros((n, n))
    gamma_t = np.full((n, n), tangential_damping(dem_timestep))
    return [
        f"fix m_kn  all property/global kn peratomtypepair {n} {_matrix(k_n)}",
        f"fix m_kt  all property/global kt peratomtypepair {n} {_matrix(k_t)}",
        f"fix m_gn  all property/global gamman peratomtypepair {n} {_matrix(gamma_n)}",
        f"fix m_gt  all property/global gammat peratomtypepair {n} {_matrix(gamma_t)}",
        f"fix m_cof all property/global coefficientFriction peratomtypepair {n} {_matrix(friction)}",
        f"pair_style gran {MODEL}",
        "pair_coeff * *",
    ]


def wall_fix(fix_id: str, wall_type: int, primitive: str) -> str:
    """A granular wall plane with the particles' contact model (primitive e.g. "xplane 0.0")."""
    return f"fix {fix_id} all wall/gran {MODEL} primitive type {wall_type} {primitive}"
