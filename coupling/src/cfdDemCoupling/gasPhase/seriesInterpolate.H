/*---------------------------------------------------------------------------*\
Function
    Foam::cfdDem::seriesInterpolate

Description
    Face value of a cell conductance k (flux per unit pressure gradient) as
    two half cells in series: 1/k_f = (1 - w_f)/k_P + w_f/k_N with w_f the
    linear weight of P (reverseLinear on 1/k, OpenFOAM's `harmonic`). Where k
    jumps by orders of magnitude across one face (a packed bed cell next to
    an empty one: eps^2/(A) is about 100x larger above the bed) the linear
    mean is set by the large value and the face passes the flux with almost
    no pressure drop: the half cell below the bed surface then carries none
    of its drag. In series, p_P - p_N is the sum of the two half-cell drops
    (Patankar 1980, sec. 4.2-3, for a conductivity jump).

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_seriesInterpolate_H
#define cfdDem_seriesInterpolate_H

#include "volFields.H"
#include "surfaceFields.H"

namespace Foam
{
namespace cfdDem
{

tmp<surfaceScalarField> seriesInterpolate(const volScalarField& k);

} // End namespace cfdDem
} // End namespace Foam

#endif
