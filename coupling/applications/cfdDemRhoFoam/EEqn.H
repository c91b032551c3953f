// Gas sensible enthalpy (low Mach: no dp/dt, no kinetic energy):
//   d(eps rho h)/dt + div(eps phi h) - div(eps alpha grad h)
//     = H (T_p - T) + Sm h
// with H (T_p - T) = HTp - H T the particle heat (particleThermalExchange),
// semi-implicit: T linearised about the current iterate,
//   T ~ T* + (h - h*)/c_p,
// and the same linearised T (TLin) handed back to the particles, so the
// heat the gas receives is the heat the particles give. The boundary terms of
// the solved equation are kept for the energy balance of monitors/thermal.csv.
if (solveEnergy)
{
    volScalarField& he = thermo.he();
    const volScalarField Cp(thermo.Cp());
    const volScalarField Tstar("Tstar", thermo.T());
    const volScalarField hestar("hestar", he);
    const surfaceScalarField conductance
    (
        "conductance", epsf*fvc::interpolate(thermo.alpha())
    );

    fvScalarMatrix EEqn
    (
        fvm::ddt(epsGas, rho, he)
      + fvm::div(epsPhi, he, "div(epsPhi,h)")
      - fvm::laplacian(conductance, he)
     ==
        HTp - H*Tstar + H*hestar/Cp - fvm::Sp(H/Cp, he)
      + fvm::Sp(Sm, he)
    );

    EEqn.solve();
    gasBoundaryFlows = cfdDem::boundaryHeatFlow(epsPhi, conductance, he);

    TLin = Tstar + (he - hestar)/Cp;
}
