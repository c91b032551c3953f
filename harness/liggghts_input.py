"""The run folder's `in.liggghts` (form fixed by harness/RUN_FOLDER.md)."""

from __future__ import annotations

from harness import contact_lines
from harness.derived import ResolvedRun


def neighbor_skin(r: ResolvedRun) -> float:
    """Skin of a tenth of the largest diameter (LIGGGHTS rebuilds lists on demand)."""
    return 0.1 * max(p.diameter for p in r.spec.particles)


def liggghts_script(r: ResolvedRun) -> str:
    c = r.contact
    n = c.k_n.shape[0]
    wall = n
    walls = [("x0", "xplane", 0.0), ("x1", "xplane", r.Lx), ("y0", "yplane", 0.0),
             ("z0", "zplane", 0.0), ("z1", "zplane", r.Lz)]
    lines = [
        f"# {r.case} {r.run_id} ({r.tier}): written by harness generate; no run command",
        "# (the coupled solver drives the DEM steps). Contact parameters from report eq. 2,",
        f"# k_n = {c.k_n[0, 0]:.6g} N/m for all pairs, gamman = eta_n/m_eff per pair from e;",
        "# Coulomb sliding friction: gammat = (2/7)/dt_DEM, kt unused (coupling/README.md).",
        "atom_style      granular",
        "atom_modify     map array",
        "boundary        f f f",
        "newton          off",
        "communicate     single vel yes",
        "units           si",
        # map xyz: rank = i + px (j + py k), x fastest, as OpenFOAM's simple decomposition;
        # the default (MPI Cartesian, z fastest) puts the sub-boxes of a 2-D or 3-D grid on
        # other ranks than the cells (the solver stops: decompositions not aligned)
        "processors      ${px} ${py} ${pz} map xyz",
        'if "${restarted} == 1" then "read_restart ${restart}" else "read_data particles.data"',
        f"neighbor        {neighbor_skin(r):.6g} bin",
        "neigh_modify    delay 0",
        f"# materials: particle types 1..{n - 1}, wall type {wall}",
        *contact_lines.property_lines(c.k_n, c.gamma_n, c.dem_timestep, c.friction),
    ]
    for name, plane, value in walls:
        lines.append(contact_lines.wall_fix(f"wall_{name}", wall, f"{plane} {value!r}"))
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
