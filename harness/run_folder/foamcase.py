"""The OpenFOAM half of a run folder (system/, constant/, 0/), written with PyFoam from the
builder's options (harness/run_folder/options.py; form: contracts/RUN_FOLDER.md)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

# PyFoam asks `tput` for terminal colours when it is imported; without TERM (cron, CI,
# Slurm) tput writes an error line to stderr, which would break the one-line error
# contract of `harness generate`. A dumb terminal has no colours and no complaint.
os.environ.setdefault("TERM", "dumb")

from PyFoam.Basics.DataStructures import DictProxy, Dimension, Field, Vector  # noqa: E402
from PyFoam.RunDictionary.ParsedParameterFile import ParsedParameterFile  # noqa: E402

from PyFoam.RunDictionary.ParsedParameterFile import FoamStringParser  # noqa: E402

from harness.spec.derived import MAX_COURANT
from harness.run_folder.dpmfoam_files import write_dpmfoam_files
from harness.run_folder.options import BoxMesh, DemOptions, GasOptions, RunFolderOptions, Schedule, SolverTolerances, ThermalOptions


def _dict(**items: Any) -> DictProxy:
    d = DictProxy()
    for k, v in items.items():
        d[k] = v
    return d


def _proxy(items: dict[str, Any]) -> DictProxy:
    """A plain dict (nested dicts: sub-dictionaries) as PyFoam's ordered dictionary."""
    d = DictProxy()
    for k, v in items.items():
        d[k] = _proxy(v) if isinstance(v, dict) else v
    return d


def write_foam_file(path: Path, content: DictProxy, cls: str = "dictionary", location: str | None = None) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    # no length prefixes: blockMesh reads `blocks` as a token stream, not a counted list
    f = ParsedParameterFile(str(path), dontRead=True, createZipped=False, longListOutputThreshold=None)
    header = {"version": "2.0", "format": "ascii", "class": cls, "object": path.name}
    if location:
        header["location"] = f'"{location}"'
    f.header = header
    f.content = content
    f.writeFile()


# --- system/ -----------------------------------------------------------------------------


def block_mesh_dict(mesh: BoxMesh) -> DictProxy:
    xe = [mesh.x_segments[0][0]] + [s[1] for s in mesh.x_segments]
    ze = [mesh.z_segments[0][0]] + [s[1] for s in mesh.z_segments]
    nx1 = len(xe)

    def v(i: int, j: int, k: int) -> int:
        return k * nx1 * 2 + j * nx1 + i

    vertices = [Vector(x + (mesh.top_shear if j == 1 else 0.0), y, z)
                for z in ze for j, y in enumerate((0.0, mesh.height)) for x in xe]
    blocks: list[Any] = []
    inlet, jet, outlet, walls = [], [], [], []
    for k, (z0, z1, nz) in enumerate(mesh.z_segments):
        for i, (x0, x1, nx) in enumerate(mesh.x_segments):
            hexa = [v(i, 0, k), v(i + 1, 0, k), v(i + 1, 1, k), v(i, 1, k),
                    v(i, 0, k + 1), v(i + 1, 0, k + 1), v(i + 1, 1, k + 1), v(i, 1, k + 1)]
            blocks += ["hex", hexa, Vector(nx, mesh.y_cells, nz), "simpleGrading", Vector(1, 1, 1)]
            bottom = [hexa[0], hexa[1], hexa[5], hexa[4]]
            jc = mesh.jet_corner
            is_jet = jc is not None and abs(x0 - jc[0]) < 1e-12 and abs(z0 - jc[1]) < 1e-12
            (jet if is_jet else inlet).append(bottom)
            outlet.append([hexa[3], hexa[7], hexa[6], hexa[2]])
            if i == 0:
                walls.append([hexa[0], hexa[4], hexa[7], hexa[3]])
            if i == len(mesh.x_segments) - 1:
                walls.append([hexa[1], hexa[2], hexa[6], hexa[5]])
            if k == 0:
                walls.append([hexa[0], hexa[3], hexa[2], hexa[1]])
            if k == len(mesh.z_segments) - 1:
                walls.append([hexa[4], hexa[5], hexa[6], hexa[7]])
    boundary: list[Any] = ["inlet", _dict(type="patch", faces=inlet)]
    if jet:
        boundary += ["jet", _dict(type="patch", faces=jet)]
    boundary += ["outlet", _dict(type="patch", faces=outlet), "walls", _dict(type="wall", faces=walls)]
    return _dict(scale=1, vertices=vertices, blocks=blocks, edges=[], boundary=boundary, mergePatchPairs=[])


def control_dict(o: RunFolderOptions) -> DictProxy:
    t = o.time
    d = _dict(
        application=o.solver, startFrom="latestTime", startTime=0, stopAt="endTime",
        endTime=t.end_time, deltaT=t.first_delta_t, writeControl="adjustableRunTime",
        writeInterval=t.write_interval, purgeWrite=0, writeFormat="ascii",
        writePrecision=t.write_precision, writeCompression="off", timeFormat="general",
        timePrecision=t.time_precision, runTimeModifiable="false", adjustTimeStep="yes" if t.adjust_time_step else "no",
        maxCo=MAX_COURANT, maxDeltaT=t.max_delta_t,
    )
    if o.function_objects.strip():
        d["functions"] = FoamStringParser(o.function_objects).data
    return d


def _div_schemes() -> DictProxy:
    d = DictProxy()
    d["default"] = ("Gauss", "linear")
    d["div(epsPhi,U)"] = ("Gauss", "limitedLinearV", 1)
    # cfdDemRhoFoam: bounded convection of enthalpy and species
    d["div(epsPhi,h)"] = ("Gauss", "limitedLinear", 1)
    d["div(epsPhi,Yi)"] = ("Gauss", "limitedLinear01", 1)
    return d


def fv_schemes() -> DictProxy:
    return _dict(
        ddtSchemes=_dict(default="Euler"),
        gradSchemes=_dict(default=("Gauss", "linear")),
        # bounded scheme for the gas momentum convection (the solver's epsPhi flux);
        # central for everything else (the viscous dev2 term must be linear)
        divSchemes=_div_schemes(),
        laplacianSchemes=_dict(default=("Gauss", "linear", "corrected")),
        interpolationSchemes=_dict(default="linear"),
        snGradSchemes=_dict(default="corrected"),
    )


def fv_solution(tol: SolverTolerances) -> DictProxy:
    p = _dict(solver="GAMG", smoother="GaussSeidel", tolerance=tol.pressure, relTol=tol.pressure_rel)
    p_final = _dict(solver="GAMG", smoother="GaussSeidel", tolerance=tol.pressure, relTol=0)
    if tol.transported_solver == "PBiCGStab":
        transported = _dict(solver="PBiCGStab", preconditioner="DILU", tolerance=tol.transported, relTol=0)
    else:
        transported = _dict(solver="smoothSolver", smoother="symGaussSeidel", tolerance=tol.transported, relTol=0)
    solvers = DictProxy()
    solvers["p"] = p
    solvers["pFinal"] = p_final
    solvers['"(U|UFinal|T|TFinal|h|hFinal|Yi|YiFinal|rho|rhoFinal)"'] = transported
    pimple = _dict(nOuterCorrectors=1, nCorrectors=2, nNonOrthogonalCorrectors=0, momentumPredictor="yes")
    if tol.pressure_reference:
        pimple["pRefCell"] = 0
        pimple["pRefValue"] = 0
    return _dict(solvers=solvers, PIMPLE=pimple)


def decompose_par_dict(decomposition: tuple[int, int, int]) -> DictProxy:
    px, py, pz = decomposition
    return _dict(numberOfSubdomains=px * py * pz, method="simple", coeffs=_dict(n=Vector(px, py, pz)))


# --- constant/ ---------------------------------------------------------------------------


def transport_properties(gas: GasOptions) -> DictProxy:
    d = _dict(rhoGas=(Dimension(1, -3, 0, 0, 0, 0, 0), gas.density),
              muGas=(Dimension(1, -1, -1, 0, 0, 0, 0), gas.viscosity))
    th = gas.thermal
    if th is not None:
        d["thermal"] = _proxy(th.transport)
        if th.species_dictionary is not None:
            d["species"] = _proxy(th.species_dictionary)
    return d


def kinematic_transport_properties(gas: GasOptions) -> DictProxy:
    """OpenFOAM's incompressible solvers (pimpleFoam): a Newtonian gas of kinematic
    viscosity nu = mu / rho."""
    return _dict(transportModel="Newtonian", nu=gas.viscosity / gas.density)


def coupling_properties(o: RunFolderOptions, dem: DemOptions) -> DictProxy:
    monitors = DictProxy()
    for m in o.monitors:
        md = _dict(type=m.type, interval=m.interval)
        if m.boxes:
            md["boxes"] = [[Vector(*a), Vector(*b)] for a, b in m.boxes]
        if m.field:
            md["field"] = m.field
        monitors[m.name] = md
    d = _dict(
        demScript="in.liggghts", demTimeStep=dem.dem_timestep, dragModel=o.gas.drag_model,
        voidFractionModel="divided", couplingInterval=1, conservationLog="yes" if o.conservation_log else "no",
        dumpInterval=o.time.write_interval, monitors=monitors,
    )
    if o.gas.thermal is not None:
        # cfdDemRhoFoam's monitors/thermal.csv
        d["thermalLogInterval"] = o.gas.thermal.log_interval
    return d


# --- 0/ ----------------------------------------------------------------------------------


def _table(schedule: Schedule) -> tuple[str, list[list[Any]]]:
    pts = list(schedule)
    if len(pts) == 1:
        pts.append((pts[0][0] + 1.0, pts[0][1]))  # a table needs two points to be a table
    return ("table", [[t, Vector(0, u, 0)] for t, u in pts])


def velocity_field(gas: GasOptions) -> DictProxy:
    bf = DictProxy()
    bf["inlet"] = _dict(type="uniformFixedValue", uniformValue=_table(gas.inlet))
    if gas.jet is not None:
        bf["jet"] = _dict(type="uniformFixedValue", uniformValue=_table(gas.jet))
    bf["outlet"] = (_dict(type="noSlip") if gas.closed else
                    _dict(type="pressureInletOutletVelocity", value=Field(Vector(0, 0, 0))))
    bf["walls"] = _dict(type="slip" if gas.slip_walls else "noSlip")
    return _dict(dimensions=Dimension(0, 1, -1, 0, 0, 0, 0), internalField=Field(Vector(0, 0, 0)), boundaryField=bf)


def pressure_field(gas: GasOptions) -> DictProxy:
    # incompressible: relative to the outlet; ideal gas (cfdDemRhoFoam): absolute
    p0 = gas.thermal.outlet_pressure if gas.thermal is not None else 0.0
    bf = DictProxy()
    bf["inlet"] = _dict(type="fixedFluxPressure", value=Field(p0))
    if gas.jet is not None:
        bf["jet"] = _dict(type="fixedFluxPressure", value=Field(p0))
    bf["outlet"] = _dict(type="fixedFluxPressure" if gas.closed else "fixedValue", value=Field(p0))
    bf["walls"] = _dict(type="fixedFluxPressure", value=Field(p0))
    dims = Dimension(0, 2, -2, 0, 0, 0, 0) if gas.kinematic_units else Dimension(1, -1, -2, 0, 0, 0, 0)
    return _dict(dimensions=dims, internalField=Field(p0), boundaryField=bf)


# --- thermal cases (cfdDemRhoFoam) ---------------------------------------------------------


def thermophysical_properties(th: ThermalOptions, viscosity: float) -> DictProxy:
    """heRhoThermo / multiComponentMixture: constant c_p, mu and Pr per species, perfect
    gas; Pr = c_p mu / k so that each species has the conductivity ``transport.kappa``."""
    d = _dict(
        thermoType=_dict(type="heRhoThermo", mixture="multiComponentMixture", transport="const",
                         thermo="hConst", equationOfState="perfectGas", specie="specie",
                         energy="sensibleEnthalpy"),
    )
    d["species"] = [name for name, _, _ in th.gas_species]
    kappa = th.transport["kappa"]
    for name, w, cp in th.gas_species:
        d[name] = _dict(
            specie=_dict(molWeight=w * 1e3),  # kg/kmol
            thermodynamics=_dict(Cp=cp, Hf=0),
            transport=_dict(mu=viscosity, Pr=cp * viscosity / kappa),
        )
    return d


def temperature_field(gas: GasOptions) -> DictProxy:
    th = gas.thermal
    assert th is not None
    bf = DictProxy()
    if gas.closed:
        for patch in ("inlet", "outlet", "walls"):
            bf[patch] = _dict(type="zeroGradient")  # adiabatic
    else:
        bf["inlet"] = _dict(type="fixedValue", value=Field(th.inlet_temperature))
        if gas.jet is not None:
            bf["jet"] = _dict(type="fixedValue", value=Field(th.inlet_temperature))
        bf["outlet"] = _dict(type="inletOutlet", inletValue=Field(th.inlet_temperature),
                             value=Field(th.initial_temperature))
        bf["walls"] = (_dict(type="zeroGradient") if gas.adiabatic_walls else
                       _dict(type="fixedValue", value=Field(th.wall_temperature)))
    return _dict(dimensions=Dimension(0, 0, 0, 1, 0, 0, 0), internalField=Field(th.initial_temperature), boundaryField=bf)


def species_field(gas: GasOptions, name: str) -> DictProxy:
    """Mass fraction of one species: its initial value, at the inlet that value or a
    ramp table ((t, Y), ...)."""
    th = gas.thermal
    assert th is not None
    sf = next(f for f in th.species_fields if f.name == name)
    bf = DictProxy()
    if gas.closed:
        for patch in ("inlet", "outlet", "walls"):
            bf[patch] = _dict(type="zeroGradient")
    else:
        if sf.inlet_ramp is not None:
            inlet = _dict(type="uniformFixedValue", uniformValue=("table", [list(p) for p in sf.inlet_ramp]))
        else:
            inlet = _dict(type="fixedValue", value=Field(sf.initial))
        bf["inlet"] = inlet
        if gas.jet is not None:
            bf["jet"] = inlet
        bf["outlet"] = _dict(type="inletOutlet", inletValue=Field(sf.initial), value=Field(sf.initial))
        bf["walls"] = _dict(type="zeroGradient")
    return _dict(dimensions=Dimension(0, 0, 0, 0, 0, 0, 0), internalField=Field(sf.initial), boundaryField=bf)


def write_foam_case(folder: Path, o: RunFolderOptions) -> None:
    write_foam_file(folder / "system" / "blockMeshDict", block_mesh_dict(o.mesh), location="system")
    write_foam_file(folder / "system" / "controlDict", control_dict(o), location="system")
    write_foam_file(folder / "system" / "decomposeParDict", decompose_par_dict(o.decomposition), location="system")
    write_foam_file(
        folder / "constant" / "g",
        _dict(dimensions=Dimension(0, 1, -2, 0, 0, 0, 0), value=Vector(0, -9.81, 0)),
        cls="uniformDimensionedVectorField", location="constant",
    )
    if o.cloud is not None:
        write_dpmfoam_files(folder, o)
        return
    write_foam_file(folder / "system" / "fvSchemes", fv_schemes(), location="system")
    write_foam_file(folder / "system" / "fvSolution", fv_solution(o.tolerances), location="system")
    if o.gas.kinematic_units:
        write_foam_file(folder / "constant" / "transportProperties", kinematic_transport_properties(o.gas),
                        location="constant")
        write_foam_file(folder / "constant" / "turbulenceProperties", _dict(simulationType="laminar"),
                        location="constant")
    else:
        write_foam_file(folder / "constant" / "transportProperties", transport_properties(o.gas), location="constant")
    if o.dem is not None:
        write_foam_file(folder / "constant" / "couplingProperties", coupling_properties(o, o.dem),
                        location="constant")
    write_foam_file(folder / "0" / "U", velocity_field(o.gas), cls="volVectorField", location="0")
    write_foam_file(folder / "0" / "p", pressure_field(o.gas), cls="volScalarField", location="0")
    th = o.gas.thermal
    if th is not None:
        write_foam_file(folder / "constant" / "thermophysicalProperties",
                        thermophysical_properties(th, o.gas.viscosity), location="constant")
        write_foam_file(folder / "0" / "T", temperature_field(o.gas), cls="volScalarField", location="0")
        for name, _, _ in th.gas_species:
            write_foam_file(folder / "0" / name, species_field(o.gas, name), cls="volScalarField", location="0")
