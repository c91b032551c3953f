"""A compact writer of verification run folders (layout: harness/RUN_FOLDER.md).

The validation cases have their own generator; this one writes only what the
verification cases need: a box, uniform inlet (velocity table), particles given
as arrays, optional frozen particles, monitors and OpenFOAM function objects
(pressure probes, patch averages) for the pressure readings.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from harness.run_folder_schema import RUN_SCHEMA, Commands, ParticleTypeEntry, RunManifest, write_run_manifest
from harness.verification.liggghts import ContactSpec, ParticleType, material_block, wall_fix

FOAM_HEADER = """FoamFile
{{
    version     2.0;
    format      ascii;
    class       {cls};
    object      {obj};
}}
"""


@dataclass(frozen=True)
class Box:
    lx: float
    ly: float
    lz: float
    nx: int
    ny: int
    nz: int

    @property
    def cell_volume(self) -> float:
        return self.lx * self.ly * self.lz / (self.nx * self.ny * self.nz)


@dataclass
class VerificationCase:
    box: Box
    types: list[ParticleType]
    contact: ContactSpec
    particle_type: np.ndarray  # (N,) ints from 1
    positions: np.ndarray  # (N, 3) m
    inlet_table: list[tuple[float, float]]  # (time, superficial velocity)
    end_time: float
    tau_coll: float = 1e-4
    rho_gas: float = 1.2
    mu_gas: float = 1.8e-5
    frozen: bool = False
    gas_slip_walls: bool = False
    conservation_log: bool = False
    max_delta_t: float = 5e-4
    write_interval: float | None = None
    decomposition: tuple[int, int, int] = (1, 1, 1)
    monitors: dict[str, dict[str, object]] = field(default_factory=dict)
    function_objects: str = ""
    # Linear-solver tolerance; decomposition check: tight, so that 1 and 2 ranks
    # differ by round-off rather than by solver tolerance.
    solver_tolerance: float = 1e-8
    p_rel_tol: float = 0.01
    # The cases' drag law; a check of one branch (Ergun) selects GidaspowSharp
    drag_model: str = "GidaspowBlended"

    @property
    def dem_time_step(self) -> float:
        return self.tau_coll / 32.0

    @property
    def n_ranks(self) -> int:
        px, py, pz = self.decomposition
        return px * py * pz


def _foam(path: Path, cls: str, obj: str, body: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(FOAM_HEADER.format(cls=cls, obj=obj) + "\n" + body.strip() + "\n")


def _vec(v: tuple[float, float, float] | list[float]) -> str:
    return "(" + " ".join(f"{c:.10g}" for c in v) + ")"


def _monitor_entry(name: str, spec: dict[str, object]) -> str:
    lines = [f"    {name}", "    {"]
    for key, value in spec.items():
        if key == "boxes":
            boxes = " ".join(f"({_vec(lo)} {_vec(hi)})" for lo, hi in value)  # type: ignore[misc]
            lines.append(f"        boxes ( {boxes} );")
        else:
            lines.append(f"        {key} {value};")
    lines.append("    }")
    return "\n".join(lines)


def _in_liggghts(case: VerificationCase) -> str:
    b = case.box
    n_types = len(case.types)
    wall_t = n_types + 1
    walls = "\n".join(
        wall_fix(f"wall_{i}", wall_t, prim)
        for i, prim in enumerate(
            [f"xplane 0.0", f"xplane {b.lx:.10g}", "yplane 0.0", "zplane 0.0", f"zplane {b.lz:.10g}"]
        )
    )
    skin = 0.5 * max(t.diameter for t in case.types)
    integrate = (
        "# frozen bed: no time integration, the particles stay where they are"
        if case.frozen
        else "fix integrate all nve/sphere"
    )
    return f"""# written by harness.verification.runfolder
atom_style      granular
atom_modify     map array
boundary        f f f
newton          off
communicate     single vel yes
units           si
processors      ${{px}} ${{py}} ${{pz}}
if "${{restarted}} == 1" then "read_restart ${{restart}}" else "read_data particles.data"
neighbor        {skin:.10g} bin
neigh_modify    delay 0
{material_block(case.types, case.contact, case.dem_time_step)}
{walls}
timestep        {case.dem_time_step:.10g}
fix gravity all gravity 9.81 vector 0 -1 0
{integrate}
"""


def _particles_data(case: VerificationCase) -> str:
    b = case.box
    lines = [
        "# particles of a verification case, written by harness.verification.runfolder",
        "",
        f"{len(case.positions)} atoms",
        f"{len(case.types) + 1} atom types",
        "",
        f"0 {b.lx:.10g} xlo xhi",
        f"0 {b.ly:.10g} ylo yhi",
        f"0 {b.lz:.10g} zlo zhi",
        "",
        "Atoms",
        "",
    ]
    for i, (t, (x, y, z)) in enumerate(zip(case.particle_type, case.positions), start=1):
        pt = case.types[int(t) - 1]
        lines.append(f"{i} {int(t)} {pt.diameter:.10g} {pt.density:.10g} {x:.10g} {y:.10g} {z:.10g}")
    return "\n".join(lines) + "\n"


def solve_command(case: VerificationCase) -> list[str]:
    n = case.n_ranks
    return ["cfdDemFoam"] if n == 1 else ["mpirun", "-np", str(n), "cfdDemFoam", "-parallel"]


def write_run_folder(folder: Path, case: VerificationCase, case_name: str) -> Path:
    b = case.box
    # A fresh folder: left-over time directories would make the solver resume.
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    (folder / "monitors").mkdir(exist_ok=True)
    (folder / "dem").mkdir(exist_ok=True)
    _foam(folder / "system/blockMeshDict", "dictionary", "blockMeshDict", f"""
convertToMeters 1;
vertices ( (0 0 0) ({b.lx:.10g} 0 0) ({b.lx:.10g} {b.ly:.10g} 0) (0 {b.ly:.10g} 0)
           (0 0 {b.lz:.10g}) ({b.lx:.10g} 0 {b.lz:.10g}) ({b.lx:.10g} {b.ly:.10g} {b.lz:.10g}) (0 {b.ly:.10g} {b.lz:.10g}) );
blocks ( hex (0 1 2 3 4 5 6 7) ({b.nx} {b.ny} {b.nz}) simpleGrading (1 1 1) );
boundary
(
    inlet  {{ type patch; faces ((0 1 5 4)); }}
    outlet {{ type patch; faces ((3 7 6 2)); }}
    walls  {{ type wall;  faces ((0 4 7 3) (1 2 6 5) (0 3 2 1) (4 5 6 7)); }}
);
""")
    write_interval = case.write_interval or case.end_time
    _foam(folder / "system/controlDict", "dictionary", "controlDict", f"""
application     cfdDemFoam;
startFrom       latestTime;
startTime       0;
stopAt          endTime;
endTime         {case.end_time:.10g};
deltaT          {min(case.max_delta_t, 32 * case.dem_time_step):.10g};
adjustTimeStep  yes;
maxCo           0.9;
maxDeltaT       {case.max_delta_t:.10g};
writeControl    adjustableRunTime;
writeInterval   {write_interval:.10g};
purgeWrite      0;
writeFormat     ascii;
writePrecision  12;
writeCompression off;
timeFormat      general;
timePrecision   8;
runTimeModifiable false;
functions
{{
{case.function_objects}
}}
""")
    _foam(folder / "system/fvSchemes", "dictionary", "fvSchemes", """
ddtSchemes { default Euler; }
gradSchemes { default Gauss linear; }
divSchemes
{
    default Gauss linear;
    div(epsPhi,U) Gauss limitedLinearV 1;
}
laplacianSchemes { default Gauss linear corrected; }
interpolationSchemes { default linear; }
snGradSchemes { default corrected; }
""")
    tol, rel = case.solver_tolerance, case.p_rel_tol
    _foam(folder / "system/fvSolution", "dictionary", "fvSolution", f"""
solvers
{{
    // OpenFOAM tries regex keys last-defined first: the catch-all comes first
    ".*"   {{ solver smoothSolver; smoother symGaussSeidel; tolerance {tol:g}; relTol 0; }}
    p      {{ solver GAMG; smoother GaussSeidel; tolerance {tol:g}; relTol {rel:g}; }}
    pFinal {{ solver GAMG; smoother GaussSeidel; tolerance {tol:g}; relTol 0; }}
}}
PIMPLE
{{
    nOuterCorrectors 1;
    nCorrectors      2;
    momentumPredictor yes;
    nNonOrthogonalCorrectors 0;
    pRefCell 0;
    pRefValue 0;
}}
""")
    px, py, pz = case.decomposition
    _foam(folder / "system/decomposeParDict", "dictionary", "decomposeParDict", f"""
numberOfSubdomains {case.n_ranks};
method simple;
coeffs {{ n ({px} {py} {pz}); delta 0.001; }}
""")
    _foam(folder / "constant/g", "uniformDimensionedVectorField", "g",
          "dimensions [0 1 -2 0 0 0 0];\nvalue (0 -9.81 0);")
    _foam(folder / "constant/transportProperties", "dictionary", "transportProperties", f"""
rhoGas [1 -3 0 0 0 0 0] {case.rho_gas:.10g};
muGas  [1 -1 -1 0 0 0 0] {case.mu_gas:.10g};
""")
    monitors = "\n".join(_monitor_entry(n, s) for n, s in case.monitors.items())
    _foam(folder / "constant/couplingProperties", "dictionary", "couplingProperties", f"""
demScript           in.liggghts;
demTimeStep         {case.dem_time_step:.10g};
dragModel           {case.drag_model};
voidFractionModel   divided;
couplingInterval    1;
conservationLog     {'yes' if case.conservation_log else 'no'};
dumpInterval        {write_interval:.10g};
monitors
{{
{monitors}
}}
""")
    table = " ".join(f"({t:.10g} (0 {u:.10g} 0))" for t, u in case.inlet_table)
    wall_u = "slip" if case.gas_slip_walls else "noSlip"
    _foam(folder / "0/U", "volVectorField", "U", f"""
dimensions [0 1 -1 0 0 0 0];
internalField uniform (0 0 0);
boundaryField
{{
    inlet  {{ type uniformFixedValue; uniformValue table ({table}); }}
    outlet {{ type pressureInletOutletVelocity; value uniform (0 0 0); }}
    walls  {{ type {wall_u}; }}
}}
""")
    _foam(folder / "0/p", "volScalarField", "p", """
dimensions [1 -1 -2 0 0 0 0];
internalField uniform 0;
boundaryField
{
    inlet  { type fixedFluxPressure; value uniform 0; }
    outlet { type fixedValue; value uniform 0; }
    walls  { type fixedFluxPressure; value uniform 0; }
}
""")
    (folder / "in.liggghts").write_text(_in_liggghts(case))
    (folder / "particles.data").write_text(_particles_data(case))
    prepare = [["blockMesh"]] + ([["decomposePar", "-force"]] if case.n_ranks > 1 else [])
    manifest = RunManifest(
        schema=RUN_SCHEMA,
        case=f"verify_{case_name}",
        run_id=case_name,
        tier="verification",
        np=case.n_ranks,
        solver="cfdDemFoam",
        end_time=case.end_time,
        commands=Commands(prepare=prepare, solve=[solve_command(case)]),
        particle_types=[
            ParticleTypeEntry(type=i + 1, diameter=t.diameter, density=t.density,
                              count=int(np.sum(case.particle_type == i + 1)))
            for i, t in enumerate(case.types)
        ],
        expected_outputs=["timing.json"],
    )
    write_run_manifest(folder, manifest)
    return folder


def lattice_positions(box: Box, diameter: float, y_max: float, spacing: float, wall_touching: bool = False) -> np.ndarray:
    """Simple cubic lattice of centres filling [0, Lx] x [0, y_max] x [0, Lz]; with
    wall_touching the first and last columns touch the x and z walls."""
    r = 0.5 * diameter
    def axis(length: float) -> np.ndarray:
        n = max(1, int(np.floor((length - diameter) / spacing)) + 1)
        if wall_touching and n > 1:
            return np.linspace(r, length - r, n)
        start = 0.5 * (length - (n - 1) * spacing)
        return start + spacing * np.arange(n)
    xs, zs = axis(box.lx), axis(box.lz)
    ys = r + 0.1 * diameter + spacing * np.arange(max(1, int(np.floor((y_max - diameter) / spacing)) + 1))
    gx, gy, gz = np.meshgrid(xs, ys, zs, indexing="ij")
    return np.column_stack([gx.ravel(), gy.ravel(), gz.ravel()])


def random_packing(
    box: Box, diameter: float, y_max: float, solid_fraction: float, seed: int
) -> np.ndarray:
    """Random sequential addition of non-overlapping spheres in [0,Lx]x[0,y_max]x[0,Lz]
    up to the target solid fraction (reachable up to ~0.35; RSA jams at ~0.38)."""
    rng = np.random.default_rng(seed)
    r = 0.5 * diameter
    volume = box.lx * y_max * box.lz
    n_target = int(round(solid_fraction * volume / (np.pi / 6 * diameter**3)))
    lo = np.array([r, r, r])
    hi = np.array([box.lx - r, y_max - r, box.lz - r])
    # Hash grid of cell size d: a new centre only needs the 27 neighbouring cells.
    grid: dict[tuple[int, int, int], list[int]] = {}
    pts: list[np.ndarray] = []
    attempts = 0
    while len(pts) < n_target:
        attempts += 1
        if attempts > 500 * n_target:
            raise RuntimeError(f"random packing stalled at {len(pts)}/{n_target} spheres")
        c = lo + rng.random(3) * (hi - lo)
        key = tuple(int(k) for k in np.floor(c / diameter))
        ok = True
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for j in grid.get((key[0] + dx, key[1] + dy, key[2] + dz), ()):
                        if np.sum((pts[j] - c) ** 2) < diameter**2:
                            ok = False
                            break
                    if not ok:
                        break
                if not ok:
                    break
            if not ok:
                break
        if ok:
            grid.setdefault(key, []).append(len(pts))  # type: ignore[arg-type]
            pts.append(c)
    return np.array(pts)
