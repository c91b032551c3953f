/*---------------------------------------------------------------------------*\
Function
    Foam::cfdDem::extrapolateInletHbyA

Description
    On the fixed-value, non-wall patches of U (inlets, jets) set HbyA to the
    adjacent cell's value, as fixedFluxExtrapolatedPressure does, instead of
    U_b (what constrainHbyA leaves and plain fixedFluxPressure uses).
    fixedFluxPressure (constrainPressure) then gives the boundary face the
    pressure gradient that drives the adjacent cell's momentum balance, drag
    included, to U_b: with HbyA_b = U_b it is only rho g, so the first half
    cell of a bed carries no pressure drop and its particles about half
    their drag and pressure force (coupling/README.md, "Inlet"). The
    boundary flux is U_b . S_f either way. Walls keep HbyA_b = U_b = 0.
    Used by both coupled solvers.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_inletHbyA_H
#define cfdDem_inletHbyA_H

#include "volFields.H"

namespace Foam
{
namespace cfdDem
{

void extrapolateInletHbyA(volVectorField& HbyA, const volVectorField& U);

} // End namespace cfdDem
} // End namespace Foam

#endif
