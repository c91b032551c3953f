/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::momentumExchange

Description
    Volume and momentum exchange between gas cells and particles, all
    through one share matrix w_pc (particleCellWeights):

      solid volume    (1 - eps_c) V_c = sum_p w_pc V_p
      at particle     u_p = sum_c w_pc u_c, eps_p = sum_c w_pc eps_c,
                      (grad p)_p = sum_c w_pc (grad p)_c
      drag coeff.     K_p = dragModel(eps_p, |u_p - v_p|, d_p)   (kg/s)
      gas fields      Ksl_c = sum_p w_pc K_p / V_c,
                      KslUp_c = sum_p w_pc K_p v_p / V_c
      particle force  F_p = K_p (u_p - v_p) - V_p (grad p)_p

    The gas sees -Ksl (u - KslUp/Ksl) (semi-implicit) and, writing model A's
    -eps grad p as -grad p + (1 - eps) grad p, the particle source
        S_c = -(Ksl_c u_c - KslUp_c) + (1 - eps_c)(grad p)_c .
    Summed, sum_c S_c V_c = -sum_p F_p exactly (same w_pc both ways).

    Particles on a rank boundary: every rank handles its own cells for the
    owned and ghost particles it sees; partial interpolations are summed to
    the owner by LIGGGHTS' reverse communication, owners' K_p go to the
    ghosts by forward communication. No particle list is gathered.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_momentumExchange_H
#define cfdDem_momentumExchange_H

#include "volFields.H"
#include "particleCellWeights.H"
#include "dragModel.H"

namespace Foam
{
namespace cfdDem
{

class momentumExchange
{
    liggghtsBridge& dem_;
    const voidFractionModel& voidFraction_;
    const dragModel& drag_;

    particleCellWeights weights_;

    //- Owned particles' drag coefficient (kg/s)
    scalarField Kp_;

    // Global sums of the last coupling step (for the conservation log)
    scalar particleVolume_;
    scalar solidVolumeInCells_;
    vector fluidForce_;
    vector gasSource_;

    //- Interpolate (partial, then summed to owners) into the accumulator:
    //  slots 0-2 from vf, 3 from sf, 4-6 from wf
    void interpolate
    (
        const vectorField& vf,
        const scalarField& sf,
        const vectorField& wf
    );


public:

    momentumExchange
    (
        liggghtsBridge& dem,
        const voidFractionModel& voidFraction,
        const dragModel& drag
    );


    // Member functions

        //- Read particle positions, rebuild shares, deposit eps
        void depositVolume(volScalarField& eps);

        //- Drag coefficients from the current gas velocity; fills Ksl
        //  (kg/m^3/s) and KslUp (kg/m^2/s^2). With rho (ideal gas) the
        //  drag law gets the gas density at each particle, sum_c w_pc rho_c;
        //  without, the model's reference density
        void updateDrag
        (
            const volVectorField& U,
            const volScalarField& eps,
            volScalarField& Ksl,
            volVectorField& KslUp,
            const volScalarField* rho = nullptr
        );

        //- Particle forces from the solved gas; hands them to LIGGGHTS and
        //  sums both sides of the exchange
        void updateForces
        (
            const volVectorField& U,
            const volScalarField& eps,
            const volVectorField& gradp,
            const volScalarField& Ksl,
            const volVectorField& KslUp
        );

        //- Share matrix of the last depositVolume (owned + ghost rows)
        const particleCellWeights& weights() const { return weights_; }

        scalar particleVolume() const { return particleVolume_; }
        scalar solidVolumeInCells() const { return solidVolumeInCells_; }
        const vector& fluidForce() const { return fluidForce_; }
        const vector& gasSource() const { return gasSource_; }
};


} // End namespace cfdDem
} // End namespace Foam

#endif
