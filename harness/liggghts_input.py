"""The run folder's `in.liggghts` (form fixed by harness/RUN_FOLDER.md)."""

from __future__ import annotations

import numpy as np

from harness.derived import ResolvedRun


def _matrix(values: np.ndarray) -> str:
    return " ".join(f"{v:.10g}" for v in values.ravel())


def neighbor_skin(r: ResolvedRun) -> float:
    """Skin of a tenth of the largest diameter (LIGGGHTS rebuilds lists on demand)."""
    return 0.1 * max(p.diameter for p in r.spec.particles)


def liggghts_script(r: ResolvedRun) -> str:
    c = r.contact
    n = c.k_n.shape[0]
    wall = n
    walls = [("x0", "xplane", 0.0), ("x1", "xplane", r.Lx), ("y0", "yplane", 0.0),
             ("z0", "zplane", 0.0), ("z1", "zplane", r.Lz)]
    model = "model hooke/stiffness tangential no_history"
    keys = "absolute_damping on limitForce on"
    lines = [
        f"# {r.case} {r.run_id} ({r.tier}): written by harness generate; no run command",
        "# (the coupled solver drives the DEM steps). Contact parameters from report eq. 2,",
        f"# k_n = {c.k_n[0, 0]:.6g} N/m for all pairs, eta_n per pair from e and its reduced mass.",
        "atom_style      granular",
        "atom_modify     map array",
        "boundary        f f f",
        "newton          off",
        "communicate     single vel yes",
        "units           si",
        "processors      ${px} ${py} ${pz}",
        'if "${restarted} == 1" then "read_restart ${restart}" else "read_data particles.data"',
        f"neighbor        {neighbor_skin(r):.6g} bin",
        "neigh_modify    delay 0",
        f"# materials: particle types 1..{n - 1}, wall type {wall}",
        f"fix m_kn  all property/global kn peratomtypepair {n} {_matrix(c.k_n)}",
        f"fix m_kt  all property/global kt peratomtypepair {n} {_matrix(c.k_t)}",
        f"fix m_gn  all property/global gamman_abs peratomtypepair {n} {_matrix(c.eta_n)}",
        f"fix m_gt  all property/global gammat_abs peratomtypepair {n} {_matrix(c.eta_t)}",
        f"fix m_cof all property/global coefficientFriction peratomtypepair {n} {_matrix(c.friction)}",
        f"pair_style gran {model} {keys}",
        "pair_coeff * *",
    ]
    for name, plane, value in walls:
        lines.append(f"fix wall_{name} all wall/gran {model} primitive type {wall} {plane} {value!r} {keys}")
    lines += [
        f"timestep        {c.dem_timestep:.10g}",
        "fix gravity all gravity 9.81 vector 0 -1 0",
        "fix integrate all nve/sphere",
    ]
    th = r.spec.gas.thermal
    if th is not None:
        # cfdDemRhoFoam's per-particle state; restart yes: read_restart restores it
        lines.append("# per-particle temperature (K) and CO2 loading q (kg/kg), set by the coupled solver")
        lines.append(f"fix temperature all property/atom temperature scalar yes no no {th.particle_initial_temperature!r}")
        if r.spec.gas.species is not None:
            lines.append("fix loading all property/atom loading scalar yes no no 0")
    return "\n".join(lines) + "\n"
