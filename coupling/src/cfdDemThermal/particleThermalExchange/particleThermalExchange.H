/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::particleThermalExchange

Description
    Heat and (adsorbed) mass exchange between gas cells and particles, with
    the share matrix w_pc of the momentum exchange (deposition and
    interpolation through the same w_pc, so both sides balance exactly).

    Per particle (LIGGGHTS property/atom scalars `temperature`, and
    `loading` q when an adsorption model is on):

      gas at particle   (eps, u, T, rho, c_p, Y)_p = sum_c w_pc (...)_c
      Re = eps rho |u - v| d / mu,  Pr = c_p mu / k,  h = Nu k / d,
      A = pi d^2, x = h A dt / (m c_p,p),  hA_eff = h A (1 - e^-x)/x

    hA_eff makes the particle update below the exact exponential
    T_p(t + dt) = T_g + (T_p - T_g) e^-x when T_g is frozen over the step.
    Gas source (semi-implicit in the gas temperature T):
      Q_c = HTp_c - H_c T_c,  H_c = sum_p w_pc hA_eff / V_c,
      HTp_c = sum_p w_pc hA_eff T_p / V_c
    Adsorption: q advanced exactly over dt with T_p and Y frozen; the
    adsorbed mass dm = m_0 (q_new - q), m_0 = m/(1 + q), leaves the gas
    (Sm_c = -sum_p w_pc dm / (dt V_c), kg/m^3/s) and is added to rmass
    (diameter fixed, density = m / V).
    Particle enthalpy H_p = m c_p,p (T_p - T_std) after the gas solve:
      H_p' = H_p - hA_eff dt (T_p - T_g,p) + dm (h_g,p - dH),
    with T_g,p, h_g,p interpolated from the gas temperature and sensible
    enthalpy the gas equation ended with, so that gas + particle enthalpy
    changes only by the heat of adsorption (-dH dm).

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_particleThermalExchange_H
#define cfdDem_particleThermalExchange_H

#include "volFields.H"
#include "particleCellWeights.H"
#include "liggghtsBridge.H"
#include "heatTransferModel.H"
#include "adsorptionModel.H"

namespace Foam
{
namespace cfdDem
{

class particleThermalExchange
{
    liggghtsBridge& dem_;
    const particleCellWeights& weights_;
    const heatTransferModel& heatTransfer_;
    const adsorptionModel* adsorption_;

    //- Gas conductivity (W/m/K) and viscosity (Pa s) for Re, Pr and h
    const scalar kGas_;
    const scalar muGas_;

    //- Particle heat capacity (J/kg/K) and enthalpy reference T (K)
    const scalar cpParticle_;
    const scalar Tstd_;

    //- Per owned particle, this step: hA_eff, adsorbed mass, new loading
    scalarField hAeff_;
    scalarField dm_;
    scalarField qNew_;

    // Global sums (reduced): after the last update
    scalar particleEnthalpy_;
    scalar particleMass_;
    scalar meanLoading_;
    scalar meanTemperature_;
    scalar heatToGas_;
    scalar massAdsorbed_;
    scalar nParticles_;

    //- Interpolate up to 7 cell fields into the accumulator rows
    void interpolate(const UPtrList<const scalarField>& fields);

    void sumUp();

public:

    particleThermalExchange
    (
        liggghtsBridge& dem,
        const particleCellWeights& weights,
        const heatTransferModel& heatTransfer,
        const adsorptionModel* adsorption,
        scalar kGas,
        scalar muGas,
        scalar cpParticle,
        scalar Tstd
    );

    //- Before the gas solve: coefficients of the heat source and the
    //  adsorption mass source for a step of dt. Y may be nullptr (no
    //  adsorption).
    void prepare
    (
        const volScalarField& eps,
        const volVectorField& U,
        const volScalarField& T,
        const volScalarField& rho,
        const volScalarField& Cp,
        const volScalarField* Y,
        scalar dt,
        volScalarField& H,
        volScalarField& HTp,
        volScalarField& Sm
    );

    //- After the gas solve: particle temperature, loading and mass from
    //  the gas temperature and sensible enthalpy the gas ended with
    void updateParticles
    (
        const volScalarField& Tgas,
        const volScalarField& he,
        scalar dt
    );

    //- Sum over particles of m c_p (T_p - T_std) (J)
    scalar particleEnthalpy() const { return particleEnthalpy_; }
    scalar particleMass() const { return particleMass_; }
    scalar meanLoading() const { return meanLoading_; }
    scalar meanTemperature() const { return meanTemperature_; }
    //- Heat given to the gas in the last step (J)
    scalar heatToGas() const { return heatToGas_; }
    //- Mass adsorbed in the last step (kg)
    scalar massAdsorbed() const { return massAdsorbed_; }
};

} // End namespace cfdDem
} // End namespace Foam

#endif
