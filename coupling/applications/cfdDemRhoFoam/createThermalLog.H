// The feed mole fraction (adsorption) and monitors/thermal.csv: the energy and
// mass balances of the thermal checks and of the bed (coupling/README.md,
// "Thermal and reacting coupling"); writeThermalLog(true) writes a row off the
// interval. Its cumulative columns are running totals that a restart continues.

// Feed mole fraction X = (Y_f/W_f) / sum_i (Y_i/W_i)
auto updateFeedMoleFraction = [&]()
{
    if (feedIndex < 0) return;
    volScalarField sumYbyW(Y[0]/composition.W(0));
    for (label i = 1; i < Y.size(); ++i)
    {
        sumYbyW += Y[i]/composition.W(i);
    }
    Xfeed = (Y[feedIndex]/composition.W(feedIndex))/sumYbyW;
};

const label outletPatch = mesh.boundaryMesh().findPatchID("outlet");
cfdDem::runningTotals totals
(
    mesh,
    wordList
    {
        "heat_to_gas", "mass_adsorbed", "enthalpy_in", "enthalpy_out",
        "heat_from_walls", "heat_conducted_in"
    }
);
// The boundary flows of the last energy solve (W), integrated over each step
cfdDem::boundaryHeatFlows gasBoundaryFlows;
auto addStepTotals = [&](const scalar dt)
{
    totals["heat_to_gas"] += thermalExchange.heatToGas();
    totals["mass_adsorbed"] += thermalExchange.massAdsorbed();
    totals["enthalpy_in"] += gasBoundaryFlows.enthalpyIn*dt;
    totals["enthalpy_out"] += gasBoundaryFlows.enthalpyOut*dt;
    totals["heat_from_walls"] += gasBoundaryFlows.heatFromWalls*dt;
    totals["heat_conducted_in"] += gasBoundaryFlows.heatConductedIn*dt;
};
label thermalLogIndex = -1;
auto writeThermalLog = [&](bool force)
{
    if (thermalLogInterval > 0 && !force)
    {
        const label index = label(std::floor(runTime.value()/thermalLogInterval + 1e-6));
        if (index <= thermalLogIndex) return;
        thermalLogIndex = index;
    }
    const scalarField& V = mesh.V().field();
    const scalarField epsRhoV(epsGas.primitiveField()*rho.primitiveField()*V);
    const scalar gasEnthalpy = gSum(epsRhoV*thermo.he().primitiveField());
    const scalar gasMass = gSum(epsRhoV);
    const scalar feedMass =
        feedIndex >= 0 ? gSum(epsRhoV*Y[feedIndex].primitiveField()) : 0;
    scalar outletX = 0;
    if (feedIndex >= 0 && outletPatch >= 0)
    {
        const scalarField& Xb = Xfeed.boundaryField()[outletPatch];
        const scalarField w(mag(phi.boundaryField()[outletPatch]));
        const scalar wSum = gSum(w);
        outletX = wSum > VSMALL
            ? gSum(w*Xb)/wSum
            : gSum(mesh.magSf().boundaryField()[outletPatch]*Xb)
             /gSum(mesh.magSf().boundaryField()[outletPatch]);
    }
    thermalLog.row
    (
        runTime.value(),
        scalarList
        {
            thermalExchange.particleEnthalpy(), gasEnthalpy,
            thermalExchange.particleMass(), gasMass, feedMass,
            totals["heat_to_gas"], totals["mass_adsorbed"],
            thermalExchange.meanTemperature(), thermalExchange.meanLoading(),
            gSum(thermo.T().primitiveField()*V)/gSum(V), outletX,
            totals["enthalpy_in"], totals["enthalpy_out"],
            totals["heat_from_walls"], totals["heat_conducted_in"],
            cfdDem::outletMeanTemperature(phi, thermo.T(), outletPatch)
        }
    );
};
