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

    Conservation log (sumImpulses, after the gas solve of a step of dt):
      particle impulse  J_p = sum over the step's DEM substeps k and owned
                        particles of F_p(v_p(t_k)) dt_DEM, with the drag
                        re-evaluated at each substep (cfdDragFix)
      gas impulse       J_g = dt sum_c V_c [ -rho (D & u)_c
                                + reconstruct((1 - e_f) snGrad(p) |Sf|)_c ]
    where D is the drag matrix as assembled into the gas momentum equation
    (D & u = Ksl/rho u - KslUp/rho for cfdDemFoam), u and p the solved gas
    velocity and pressure of the step, and e_f the face factor of the gas'
    pressure force -e_f snGrad(p) |Sf| as the flux equation holds it (eps_f
    in model A): the second term is that force's part beyond -grad p (the
    reconstructed face gradient also handed to the particles). The two are
    not equal by construction: the gas holds the drag frozen at the particle
    velocities of the coupling, the particles feel it at their current
    velocity, and the particles' substeps of step n use the exchange
    assembled in step n-1 (coupling/README.md, "Exchange balance").

    Particles on a rank boundary: every rank handles its own cells for the
    owned and ghost particles it sees; partial interpolations are summed to
    the owner by LIGGGHTS' reverse communication, owners' K_p go to the
    ghosts by forward communication. No particle list is gathered.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_momentumExchange_H
#define cfdDem_momentumExchange_H

#include "volFields.H"
#include "surfaceFields.H"
#include "fvMatrices.H"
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
    vector particleImpulse_;
    vector gasImpulse_;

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
        //  sums them (at the particles' current velocity)
        void updateForces
        (
            const volVectorField& U,
            const volScalarField& eps,
            const volVectorField& gradp
        );

        //- Both sides of the momentum exchange over the gas step of length
        //  dt just solved (see the class description): dragEqn is the drag
        //  matrix as added to the gas momentum equation, rhoScale the
        //  factor that makes its (D & U) a force per volume (rhoGas for an
        //  equation divided by the density, 1 otherwise), pressureFaceFactor
        //  e_f of the face pressure force. Call after the last pressure
        //  corrector and before the next DEM run.
        void sumImpulses
        (
            const fvVectorMatrix& dragEqn,
            const scalar rhoScale,
            const volVectorField& U,
            const volScalarField& p,
            const surfaceScalarField& pressureFaceFactor,
            const scalar dt
        );

        //- Share matrix of the last depositVolume (owned + ghost rows)
        const particleCellWeights& weights() const { return weights_; }

        scalar particleVolume() const { return particleVolume_; }
        scalar solidVolumeInCells() const { return solidVolumeInCells_; }
        //- Sum of the fluid forces last handed to LIGGGHTS (N)
        const vector& fluidForce() const { return fluidForce_; }

        //- Fluid impulse on all particles over the step's DEM substeps (N s)
        const vector& particleImpulse() const { return particleImpulse_; }

        //- Impulse the gas equations received from the particles (N s)
        const vector& gasImpulse() const { return gasImpulse_; }
};


} // End namespace cfdDem
} // End namespace Foam

#endif
