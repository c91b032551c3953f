/*---------------------------------------------------------------------------*\
Function
    Foam::cfdDem::boundaryHeatFlow

Description
    The gas's enthalpy and heat flows through the domain boundary (W), from the
    boundary terms of the discretised energy equation of cfdDemRhoFoam (EEqn.H):
    convection F_b h_b (F the face mass flux eps phi) and conduction
    Gamma_b snGrad(h)_b |S_b| (Gamma = eps_f alpha_f). Summed over all cells the
    equation keeps only these, the storage and the sources, so with the heat the
    particles give they close the bed's energy balance
        d(H_p + H_g)/dt = enthalpyIn - enthalpyOut + heatFromWalls
                        + heatConductedIn                (+ the mass source's).

    outletMeanTemperature: the mass-flow weighted temperature of a patch's
    outflow faces (mixing-cup mean), the area mean where nothing leaves.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_boundaryHeatFlow_H
#define cfdDem_boundaryHeatFlow_H

#include "volFields.H"
#include "surfaceFields.H"

namespace Foam
{
namespace cfdDem
{

struct boundaryHeatFlows
{
    //- Enthalpy convected in on faces where the mass flux enters (W)
    scalar enthalpyIn = 0;
    //- Enthalpy convected out on faces where it leaves (W)
    scalar enthalpyOut = 0;
    //- Heat conducted into the gas through wall patches (W; < 0: lost)
    scalar heatFromWalls = 0;
    //- Heat conducted into the gas through the other patches (W)
    scalar heatConductedIn = 0;
};

//- The flows of the equation
//      ddt(.., he) + div(massFlux, he) - laplacian(conductance, he) == ...
boundaryHeatFlows boundaryHeatFlow
(
    const surfaceScalarField& massFlux,
    const surfaceScalarField& conductance,
    const volScalarField& he
);

//- Mass-flow weighted mean of T over the faces of a patch where massFlux leaves
scalar outletMeanTemperature
(
    const surfaceScalarField& massFlux,
    const volScalarField& T,
    const label patchi
);

} // End namespace cfdDem
} // End namespace Foam

#endif
