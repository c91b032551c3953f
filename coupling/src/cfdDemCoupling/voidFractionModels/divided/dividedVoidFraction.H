/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::dividedVoidFraction

Description
    Satellite-point deposition ("divided" sphere). The unit sphere is cut
    into nRadial shells of equal volume; each shell carries nAngular points
    spread evenly over the sphere of the shell's volume-median radius
        r_i = ((i - 1/2)/nRadial)^(1/3),  i = 1..nRadial
    on a golden-angle (Fibonacci) spiral, rotated from shell to shell. Every
    point stands for the same volume V_p/(nRadial nAngular); the particle's
    share in cell c is the fraction of its points that fall in c. Points
    outside the physical box are moved to the nearest inside cell (they are
    never lumped into the centre cell), so the shares always sum to one and
    the solid volume in cells equals the particle volume exactly.

    Smoothness: with the default 3 x 20 = 60 points a particle crossing a
    cell face moves its volume in steps of 1/60 (at dx/d_p = 1.15 a sphere
    overlaps up to 8 cells).

    couplingProperties:
        voidFractionModel divided;
        dividedCoeffs { nRadial 3; nAngular 20; }   // optional, defaults

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_dividedVoidFraction_H
#define cfdDem_dividedVoidFraction_H

#include "voidFractionModel.H"
#include "vectorField.H"

namespace Foam
{
namespace cfdDem
{

class dividedVoidFraction
:
    public voidFractionModel
{
    //- Satellite offsets in the unit sphere
    vectorField offsets_;


public:

    TypeName("divided");

    dividedVoidFraction
    (
        const dictionary& couplingDict,
        const boxCellLocator& locator
    );

    //- Satellite offsets in the unit sphere (equal volumes)
    static vectorField satellites(label nRadial, label nAngular);

    virtual void weights
    (
        const point& centre,
        scalar radius,
        DynamicList<label>& cells,
        DynamicList<scalar>& shares
    ) const;
};


} // End namespace cfdDem
} // End namespace Foam

#endif
