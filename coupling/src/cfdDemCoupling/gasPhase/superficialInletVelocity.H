/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::superficialInletVelocity

Description
    The velocity boundary conditions of 0/U hold SUPERFICIAL velocities
    (harness/RUN_FOLDER.md), while the solver's U is the interstitial gas
    velocity. This class keeps a copy of U's boundary conditions, evaluates
    it at the current time (tables, ramps) and sets every fixed-value patch
    of U to
        U_b = U_superficial,b / eps_b
    so that the volumetric inflow eps_b U_b . S_f equals the prescribed
    superficial flow exactly. (Walls: 0/eps = 0.) Call update() once per
    time step and correct() after every U.correctBoundaryConditions().

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_superficialInletVelocity_H
#define cfdDem_superficialInletVelocity_H

#include "volFields.H"

namespace Foam
{
namespace cfdDem
{

class superficialInletVelocity
{
    volVectorField Usup_;

public:

    explicit superficialInletVelocity(const volVectorField& U);

    //- Evaluate the superficial boundary values at the current time
    void update();

    //- Set U's fixed-value patches to superficial / eps
    void correct(volVectorField& U, const volScalarField& eps) const;
};

} // End namespace cfdDem
} // End namespace Foam

#endif
