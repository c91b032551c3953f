/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::gasVoidFraction

Description
    The gas volume fraction the gas equations use: the deposited eps bounded
    below by epsMin = 0.36, the random close packing of monodisperse spheres
    (solid fraction 0.64, the report's "monodisperse maximum packing",
    Goldschmidt case). A mean packing cannot be denser; a cell can, when it is
    not much larger than a particle (at dx/d_p = 1.15 one centred particle is
    0.38 of the cell, two overlapping ones fill 0.76), and there the gas
    conductance eps^2 rAU and d(eps)/dt are set by how the deposition kernel
    cuts particles rather than by the bed. Particles, drag, monitors and the
    volume balance (check 5) keep the deposited eps.

    update() is called once per gas step after the deposition; on write
    times (and at start) it logs how many cells are clamped now and since
    the last write.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_gasVoidFraction_H
#define cfdDem_gasVoidFraction_H

#include "volFields.H"

namespace Foam
{
namespace cfdDem
{

class gasVoidFraction
{
    volScalarField eps_;

    //- Since the last log line: largest clamped count of a step, clamped
    //  cell-steps, gas steps
    label maxClamped_;
    label clampedCellSteps_;
    label nSteps_;
    bool logged_;

public:

    static constexpr scalar epsMin = 0.36;

    //- Bounded copy of the deposited field (same boundary types)
    explicit gasVoidFraction(const volScalarField& eps);

    //- eps_gas = max(eps, epsMin); logs the counts on write times
    void update(const volScalarField& eps);

    const volScalarField& field() const
    {
        return eps_;
    }
};

} // End namespace cfdDem
} // End namespace Foam

#endif
