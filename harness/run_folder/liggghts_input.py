"""The run folder's `in.liggghts` (form fixed by contracts/RUN_FOLDER.md), from the
builder's options (harness/run_folder/options.py)."""

from __future__ import annotations

from harness.run_folder.options import DemAloneScript, DemOptions, RunFolderOptions
from harness.spec import contact_lines


def liggghts_script(o: RunFolderOptions, dem: DemOptions) -> str:
    wall = dem.n_types + 1
    lx, _, lz = o.mesh.lengths
    walls = [("x0", "xplane", 0.0), ("x1", "xplane", lx), ("y0", "yplane", 0.0),
             ("z0", "zplane", 0.0), ("z1", "zplane", lz)]
    lines = [
        f"# {dem.title}; no run command",
        "# (the coupled solver drives the DEM steps). Contact parameters from report eq. 2,",
        f"# k_n = {dem.k_n[0, 0]:.6g} N/m for all pairs, gamman = eta_n/m_eff per pair from e;",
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
        f"neighbor        {dem.neighbour_skin:.6g} bin",
        "neigh_modify    delay 0",
        f"# materials: particle types 1..{dem.n_types}, wall type {wall}",
        *contact_lines.property_lines(dem.k_n, dem.gamma_n, dem.dem_timestep, dem.friction),
    ]
    for name, plane, value in walls:
        lines.append(contact_lines.wall_fix(f"wall_{name}", wall, f"{plane} {value!r}"))
    lines += [
        f"timestep        {dem.dem_timestep:.10g}",
        "fix gravity all gravity 9.81 vector 0 -1 0",
        "# frozen bed: no time integration, the particles stay where they are" if dem.frozen
        else "fix integrate all nve/sphere",
    ]
    th = o.gas.thermal
    if th is not None:
        # cfdDemRhoFoam's per-particle state; restart yes: read_restart restores it
        lines.append("# per-particle temperature (K) and CO2 loading q (kg/kg), set by the coupled solver")
        lines.append(f"fix temperature all property/atom temperature scalar yes no no {th.particle_temperature!r}")
        if th.adsorption:
            lines.append("fix loading all property/atom loading scalar yes no no 0")
    return "\n".join(lines) + "\n"


def dem_alone_script(o: RunFolderOptions, dem: DemOptions, script: DemAloneScript) -> str:
    """in.<name>: in.liggghts run by LIGGGHTS alone, with the variables the coupled
    solver would pass (processor grid of the decomposition, a fresh start)."""
    px, py, pz = o.decomposition
    head = (f"variable px index {px}\nvariable py index {py}\nvariable pz index {pz}\n"
            "variable restart index none\nvariable restarted index 0\n")
    return head + liggghts_script(o, dem) + "".join(f"{line}\n" for line in script.commands)
