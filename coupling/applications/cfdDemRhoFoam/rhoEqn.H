// Transported gas density: d(eps rho)/dt + div(eps phi) = Sm with the final
// flux of the step. Enthalpy and species use this rho in their time
// derivatives, so that sum_c V (eps rho h) changes only by the sources.
{
    fvScalarMatrix rhoEqn
    (
        fvm::ddt(epsGas, rho) + fvc::div(epsf*phi)
     ==
        Sm
    );
    rhoEqn.solve();
}
