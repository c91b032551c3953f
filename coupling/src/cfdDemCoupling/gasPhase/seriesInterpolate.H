/*---------------------------------------------------------------------------*\
Functions
    Foam::cfdDem::seriesInterpolate
    Foam::cfdDem::seriesFlux

Description
    Face conductance and face flux of two half cells in series (Patankar
    1980, sec. 4.2-3, for a conductivity jump). Each half cell of cell c
    passes the superficial flux density q_c - k_c grad(p): a pressure-free
    part q_c (eps HbyA) and a conductance k_c (eps^2 rAU). Over the distances
    d_P, d_N from the cell centres to the face (d = d_P + d_N) the face flux
    F is the same in both halves, so the pressure drops add:

      p_P - p_N = d_P (q_P - F)/k_P + d_N (q_N - F)/k_N

    and, with 1 - w = d_P/d the reverseLinear weight of P (w the linear one),

      F = k_f (p_P - p_N)/d + k_f [(1 - w) q_P/k_P + w q_N/k_N],
      1/k_f = (1 - w)/k_P + w/k_N.

    seriesInterpolate(k) is k_f (OpenFOAM's `harmonic`); seriesFlux(q, k, k_f)
    is the pressure-free part k_f reverseLinear(q/k) . S_f. Where k jumps by
    orders of magnitude across one face (a packed bed cell next to an empty
    one: eps^2 rAU is about 100x larger above the bed) the linear means of k
    and q are set by the open cell and the face passes the flux with almost
    no pressure drop: the half cell below the bed surface then carries none
    of its drag (coupling/README.md, "Pressure-velocity coupling").

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_seriesInterpolate_H
#define cfdDem_seriesInterpolate_H

#include "volFields.H"
#include "surfaceFields.H"

namespace Foam
{
namespace cfdDem
{

//- Face conductance k_f of two half cells in series
tmp<surfaceScalarField> seriesInterpolate(const volScalarField& k);

//- Pressure-free face flux k_f reverseLinear(q/k) . S_f consistent with k_f
tmp<surfaceScalarField> seriesFlux
(
    const volVectorField& q,
    const volScalarField& k,
    const surfaceScalarField& kf
);

//- Time (Rhie-Chow ddtCorr) part of the series face flux (superficial):
//      k_f/dt c [flux^0 reverseLinear(1/eps) - reverseLinear(q^0/eps) . S_f]
//  with q^0 = eps^0 (rho^0) U^0 the old cell momentum density per unit rho
//  of the time term and flux^0 = eps_f^0 phi^0 the old superficial face
//  flux: it replaces the interpolated old cell velocities in the time term
//  of seriesFlux by the old face flux with the same weights, so that a
//  steady state does not depend on dt (fvc::ddtCorr subtracts the linear
//  flux(U^0), not what the series flux interpolates). c as
//  OpenFOAM's ddtCouplingCoeff, 0 on boundary faces.
tmp<surfaceScalarField> seriesDdtCorr
(
    const volVectorField& q0,
    const surfaceScalarField& flux0,
    const volScalarField& eps,
    const surfaceScalarField& kf
);

} // End namespace cfdDem
} // End namespace Foam

#endif
