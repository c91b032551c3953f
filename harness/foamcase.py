"""The OpenFOAM half of a run folder, written with PyFoam (RUN_FOLDER.md)."""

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

from harness.derived import MAX_COURANT, ResolvedRun, ideal_gas_density


def _dict(**items: Any) -> DictProxy:
    d = DictProxy()
    for k, v in items.items():
        d[k] = v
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


def decomposition(np_: int, r: ResolvedRun) -> tuple[int, int, int]:
    """Split across the width (x) first: beds sit at the bottom, so a split in y would
    leave the particles on one rank; then across the depth. px must divide the x cells
    and pz the z cells (the solver's aligned-decomposition check, coupling/README.md
    "Parallel design"): Goldschmidt's 40 x 4 cells on 16 ranks is 8 x 1 x 2, not 16 x 1 x 1."""
    nx = sum(s[2] for s in r.x_segments)
    nz = sum(s[2] for s in r.z_segments)
    for px in range(min(np_, nx), 0, -1):
        if np_ % px == 0 and nx % px == 0 and nz % (np_ // px) == 0:
            return px, 1, np_ // px
    return 1, np_, 1


# --- system/ -----------------------------------------------------------------------------


def block_mesh_dict(r: ResolvedRun) -> DictProxy:
    xe = [r.x_segments[0][0]] + [s[1] for s in r.x_segments]
    ze = [r.z_segments[0][0]] + [s[1] for s in r.z_segments]
    nx1 = len(xe)

    def v(i: int, j: int, k: int) -> int:
        return k * nx1 * 2 + j * nx1 + i

    vertices = [Vector(x, y, z) for z in ze for y in (0.0, r.Ly) for x in xe]
    blocks: list[Any] = []
    inlet, jet, outlet, walls = [], [], [], []
    for k, (z0, z1, nz) in enumerate(r.z_segments):
        for i, (x0, x1, nx) in enumerate(r.x_segments):
            hexa = [v(i, 0, k), v(i + 1, 0, k), v(i + 1, 1, k), v(i, 1, k),
                    v(i, 0, k + 1), v(i + 1, 0, k + 1), v(i + 1, 1, k + 1), v(i, 1, k + 1)]
            blocks += ["hex", hexa, Vector(nx, r.y_cells, nz), "simpleGrading", Vector(1, 1, 1)]
            bottom = [hexa[0], hexa[1], hexa[5], hexa[4]]
            is_jet = r.jet_box is not None and abs(x0 - r.jet_box[0]) < 1e-12 and abs(z0 - r.jet_box[2]) < 1e-12
            (jet if is_jet else inlet).append(bottom)
            outlet.append([hexa[3], hexa[7], hexa[6], hexa[2]])
            if i == 0:
                walls.append([hexa[0], hexa[4], hexa[7], hexa[3]])
            if i == len(r.x_segments) - 1:
                walls.append([hexa[1], hexa[2], hexa[6], hexa[5]])
            if k == 0:
                walls.append([hexa[0], hexa[3], hexa[2], hexa[1]])
            if k == len(r.z_segments) - 1:
                walls.append([hexa[4], hexa[5], hexa[6], hexa[7]])
    boundary: list[Any] = ["inlet", _dict(type="patch", faces=inlet)]
    if jet:
        boundary += ["jet", _dict(type="patch", faces=jet)]
    boundary += ["outlet", _dict(type="patch", faces=outlet), "walls", _dict(type="wall", faces=walls)]
    return _dict(scale=1, vertices=vertices, blocks=blocks, edges=[], boundary=boundary, mergePatchPairs=[])


def control_dict(r: ResolvedRun) -> DictProxy:
    dt0 = min(r.max_delta_t, 32 * r.contact.dem_timestep)
    return _dict(
        application=r.spec.solver, startFrom="latestTime", startTime=0, stopAt="endTime",
        endTime=r.end_time, deltaT=dt0, writeControl="adjustableRunTime",
        writeInterval=r.tier_spec.write_interval, purgeWrite=0, writeFormat="ascii",
        writePrecision=10, writeCompression="off", timeFormat="general", timePrecision=10,
        runTimeModifiable="false", adjustTimeStep="yes", maxCo=MAX_COURANT, maxDeltaT=r.max_delta_t,
    )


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


def fv_solution() -> DictProxy:
    p = _dict(solver="GAMG", smoother="GaussSeidel", tolerance=1e-7, relTol=0.01)
    p_final = _dict(solver="GAMG", smoother="GaussSeidel", tolerance=1e-7, relTol=0)
    transported = _dict(solver="smoothSolver", smoother="symGaussSeidel", tolerance=1e-8, relTol=0)
    solvers = DictProxy()
    solvers["p"] = p
    solvers["pFinal"] = p_final
    solvers['"(U|UFinal|T|TFinal|h|hFinal|Yi|YiFinal|rho|rhoFinal)"'] = transported
    return _dict(
        solvers=solvers,
        PIMPLE=_dict(nOuterCorrectors=1, nCorrectors=2, nNonOrthogonalCorrectors=0, momentumPredictor="yes"),
    )


def decompose_par_dict(np_: int, r: ResolvedRun) -> DictProxy:
    px, py, pz = decomposition(np_, r)
    return _dict(numberOfSubdomains=np_, method="simple", coeffs=_dict(n=Vector(px, py, pz)))


# --- constant/ ---------------------------------------------------------------------------


def transport_properties(r: ResolvedRun) -> DictProxy:
    gas = r.spec.gas
    th = gas.thermal
    rho = gas.density if gas.density is not None else ideal_gas_density(th.outlet_pressure, th.gas_molar_mass, th.inlet_temperature)  # type: ignore[union-attr]
    d = _dict(rhoGas=(Dimension(1, -3, 0, 0, 0, 0, 0), rho), muGas=(Dimension(1, -1, -1, 0, 0, 0, 0), gas.viscosity))
    if th is not None:
        d["thermal"] = _dict(
            molarMass=th.gas_molar_mass,
            Cp=th.gas_heat_capacity if isinstance(th.gas_heat_capacity, float) else "mixture",
            kappa=th.gas_conductivity, pOutlet=th.outlet_pressure, TInlet=th.inlet_temperature,
            TGasInitial=th.gas_initial_temperature, TWall=th.wall_temperature,
            TParticleInitial=th.particle_initial_temperature, CpParticle=th.particle_heat_capacity,
            heatTransferModel=th.heat_transfer_model,
        )
    sp = gas.species
    if sp is not None and r.inlet_co2_mass_fraction is not None:
        a = sp.adsorption
        d["species"] = _dict(
            names=list(sp.molar_masses), molarMasses=_dict(**sp.molar_masses),
            carrier=sp.carrier, feed=sp.feed, diffusivity=sp.diffusivity,
            initialStateTime=sp.initial_state_time,
            adsorption=_dict(model=a.model, k0=a.pre_exponential, Ea=a.activation_energy, n=a.order,
                             qeCoefficient=a.equilibrium_coefficient, qeExponent=a.equilibrium_exponent,
                             heatOfAdsorption=a.heat_of_adsorption_per_mass),
        )
    return d


def coupling_properties(r: ResolvedRun) -> DictProxy:
    monitors = DictProxy()
    for m in r.monitors:
        md = _dict(type=m.type, interval=m.interval)
        if m.boxes:
            md["boxes"] = [[Vector(*a), Vector(*b)] for a, b in m.boxes]
        if m.field:
            md["field"] = m.field
        monitors[m.name] = md
    d = _dict(
        demScript="in.liggghts", demTimeStep=r.contact.dem_timestep, dragModel=r.spec.gas.drag_model,
        voidFractionModel="divided", couplingInterval=1, conservationLog="no",
        dumpInterval=r.tier_spec.write_interval, monitors=monitors,
    )
    if r.spec.gas.thermal is not None:
        # cfdDemRhoFoam's monitors/thermal.csv at the monitors' sampling rate
        d["thermalLogInterval"] = min((m.interval for m in r.monitors), default=0.0)
    return d


# --- 0/ ----------------------------------------------------------------------------------


def _table(schedule: list[tuple[float, float]]) -> tuple[str, list[list[Any]]]:
    pts = list(schedule)
    if len(pts) == 1:
        pts.append((pts[0][0] + 1.0, pts[0][1]))  # a table needs two points to be a table
    return ("table", [[t, Vector(0, u, 0)] for t, u in pts])


def velocity_field(r: ResolvedRun) -> DictProxy:
    bf = DictProxy()
    bf["inlet"] = _dict(type="uniformFixedValue", uniformValue=_table(r.inlet_schedule))
    if r.jet_schedule is not None:
        bf["jet"] = _dict(type="uniformFixedValue", uniformValue=_table(r.jet_schedule))
    bf["outlet"] = _dict(type="pressureInletOutletVelocity", value=Field(Vector(0, 0, 0)))
    bf["walls"] = _dict(type="noSlip")
    return _dict(dimensions=Dimension(0, 1, -1, 0, 0, 0, 0), internalField=Field(Vector(0, 0, 0)), boundaryField=bf)


def pressure_field(r: ResolvedRun) -> DictProxy:
    # incompressible: relative to the outlet; ideal gas (cfdDemRhoFoam): absolute
    th = r.spec.gas.thermal
    p0 = th.outlet_pressure if th is not None else 0.0
    bf = DictProxy()
    bf["inlet"] = _dict(type="fixedFluxPressure", value=Field(p0))
    if r.jet_schedule is not None:
        bf["jet"] = _dict(type="fixedFluxPressure", value=Field(p0))
    bf["outlet"] = _dict(type="fixedValue", value=Field(p0))
    bf["walls"] = _dict(type="fixedFluxPressure", value=Field(p0))
    return _dict(dimensions=Dimension(1, -1, -2, 0, 0, 0, 0), internalField=Field(p0), boundaryField=bf)


# --- thermal cases (cfdDemRhoFoam) ---------------------------------------------------------


def _gas_species(r: ResolvedRun) -> list[tuple[str, float, float]]:
    """(name, molar mass kg/mol, c_p J/kg/K) of each gas species; the carrier alone
    when the case has no species section."""
    th = r.spec.gas.thermal
    sp = r.spec.gas.species
    assert th is not None
    if sp is None:
        assert isinstance(th.gas_heat_capacity, float)
        return [("N2", th.gas_molar_mass, th.gas_heat_capacity)]
    cps = sp.heat_capacities or {}
    out = []
    for name, w in sp.molar_masses.items():
        cp = cps.get(name, th.gas_heat_capacity)
        assert isinstance(cp, float), f"species {name} has no heat capacity"
        out.append((name, w, cp))
    return out


def thermophysical_properties(r: ResolvedRun) -> DictProxy:
    """heRhoThermo / multiComponentMixture: constant c_p, mu and Pr per species, perfect
    gas; Pr = c_p mu / k so that each species has the spec's conductivity."""
    th = r.spec.gas.thermal
    assert th is not None
    mu = r.spec.gas.viscosity
    d = _dict(
        thermoType=_dict(type="heRhoThermo", mixture="multiComponentMixture", transport="const",
                         thermo="hConst", equationOfState="perfectGas", specie="specie",
                         energy="sensibleEnthalpy"),
    )
    species = _gas_species(r)
    d["species"] = [name for name, _, _ in species]
    for name, w, cp in species:
        d[name] = _dict(
            specie=_dict(molWeight=w * 1e3),  # kg/kmol
            thermodynamics=_dict(Cp=cp, Hf=0),
            transport=_dict(mu=mu, Pr=cp * mu / th.gas_conductivity),
        )
    return d


def temperature_field(r: ResolvedRun) -> DictProxy:
    th = r.spec.gas.thermal
    assert th is not None
    bf = DictProxy()
    bf["inlet"] = _dict(type="fixedValue", value=Field(th.inlet_temperature))
    if r.jet_schedule is not None:
        bf["jet"] = _dict(type="fixedValue", value=Field(th.inlet_temperature))
    bf["outlet"] = _dict(type="inletOutlet", inletValue=Field(th.inlet_temperature), value=Field(th.gas_initial_temperature))
    bf["walls"] = _dict(type="fixedValue", value=Field(th.wall_temperature))
    return _dict(dimensions=Dimension(0, 0, 0, 1, 0, 0, 0), internalField=Field(th.gas_initial_temperature), boundaryField=bf)


def species_field(r: ResolvedRun, name: str) -> DictProxy:
    """Mass fraction of one species: carrier 1 initially; the feed ramps linearly at the
    inlet from 0 to its mass fraction over feed_ramp_start .. + feed_ramp_duration."""
    sp = r.spec.gas.species
    is_feed = sp is not None and name == sp.feed
    initial = 0.0 if is_feed else 1.0
    bf = DictProxy()
    if sp is not None and r.inlet_co2_mass_fraction is not None:
        x = r.inlet_co2_mass_fraction if is_feed else 1.0 - r.inlet_co2_mass_fraction
        t0, t1 = sp.feed_ramp_start, sp.feed_ramp_start + sp.feed_ramp_duration
        inlet = _dict(type="uniformFixedValue", uniformValue=("table", [[0.0, initial], [t0, initial], [t1, x]]))
    else:
        inlet = _dict(type="fixedValue", value=Field(initial))
    bf["inlet"] = inlet
    if r.jet_schedule is not None:
        bf["jet"] = inlet
    bf["outlet"] = _dict(type="inletOutlet", inletValue=Field(initial), value=Field(initial))
    bf["walls"] = _dict(type="zeroGradient")
    return _dict(dimensions=Dimension(0, 0, 0, 0, 0, 0, 0), internalField=Field(initial), boundaryField=bf)


def write_foam_case(folder: Path, r: ResolvedRun, np_: int) -> None:
    write_foam_file(folder / "system" / "blockMeshDict", block_mesh_dict(r), location="system")
    write_foam_file(folder / "system" / "controlDict", control_dict(r), location="system")
    write_foam_file(folder / "system" / "fvSchemes", fv_schemes(), location="system")
    write_foam_file(folder / "system" / "fvSolution", fv_solution(), location="system")
    write_foam_file(folder / "system" / "decomposeParDict", decompose_par_dict(np_, r), location="system")
    write_foam_file(
        folder / "constant" / "g",
        _dict(dimensions=Dimension(0, 1, -2, 0, 0, 0, 0), value=Vector(0, -9.81, 0)),
        cls="uniformDimensionedVectorField", location="constant",
    )
    write_foam_file(folder / "constant" / "transportProperties", transport_properties(r), location="constant")
    write_foam_file(folder / "constant" / "couplingProperties", coupling_properties(r), location="constant")
    write_foam_file(folder / "0" / "U", velocity_field(r), cls="volVectorField", location="0")
    write_foam_file(folder / "0" / "p", pressure_field(r), cls="volScalarField", location="0")
    if r.spec.gas.thermal is not None:
        write_foam_file(folder / "constant" / "thermophysicalProperties", thermophysical_properties(r), location="constant")
        write_foam_file(folder / "0" / "T", temperature_field(r), cls="volScalarField", location="0")
        for name, _, _ in _gas_species(r):
            write_foam_file(folder / "0" / name, species_field(r, name), cls="volScalarField", location="0")
