/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::dragModel

Description
    Run-time selectable gas-particle drag law. A model returns the
    per-particle drag coefficient
        K_p = beta V_p / (1 - eps)          [kg/s]
    so that the drag on particle p is F_p = K_p (u_g - v_p) (coupling/README.md,
    "Equations as implemented"), where beta is the interphase momentum exchange coefficient
    per unit mixture volume. Returning K_p rather than beta lets a model
    cancel the (1 - eps) factor analytically (no 0/0 for a lone particle).

    Selected by `dragModel <name>;` in couplingProperties; a model with
    parameters reads them from `<name>Coeffs`, one without calls
    rejectCoeffs. To add a law: derive from this class, implement K(), and
    register it with addToRunTimeSelectionTable(dragModel, <class>,
    dictionary).

    Every law evaluates its drag at eps clipped to [epsMin, 1], epsMin = 0.2,
    so that an over-packed cell (possible at dx/d_p ~ 1) does not blow the
    dense-bed terms up; the clip acts on the drag only, never on the
    deposited volume fraction.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_dragModel_H
#define cfdDem_dragModel_H

#include "dictionary.H"
#include "runTimeSelectionTables.H"
#include "autoPtr.H"

namespace Foam
{
namespace cfdDem
{

class dragModel
{
protected:

        //- Gas density (kg/m^3) and dynamic viscosity (Pa s)
        const scalar rhoGas_;
        const scalar muGas_;


    // Protected member functions

        //- Fatal error if the coupling dictionary holds <name>Coeffs
        //  (for a law without coefficients)
        static void rejectCoeffs(const dictionary& couplingDict, const word& name);


public:

    TypeName("dragModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        dragModel,
        dictionary,
        (const dictionary& couplingDict, scalar rhoGas, scalar muGas),
        (couplingDict, rhoGas, muGas)
    );


    //- Lower bound of the eps a drag law is evaluated at
    static constexpr scalar epsMin = 0.2;


    // Constructors

        dragModel(scalar rhoGas, scalar muGas)
        :
            rhoGas_(rhoGas),
            muGas_(muGas)
        {}

        static autoPtr<dragModel> New
        (
            const dictionary& couplingDict,
            scalar rhoGas,
            scalar muGas
        );


    virtual ~dragModel() = default;


    // Member functions

        //- K_p (kg/s) for gas volume fraction eps at the particle, slip
        //  speed |u_g - v| (m/s), diameter d (m), particle type (from 1)
        //  and gas density rho (kg/m^3) at the particle (the ideal-gas
        //  solver passes the local density)
        virtual scalar K
        (
            scalar eps,
            scalar slip,
            scalar d,
            label type,
            scalar rho
        ) const = 0;

        //- K_p with the reference density rhoGas (constant-density gas)
        scalar K(scalar eps, scalar slip, scalar d, label type) const
        {
            return K(eps, slip, d, type, rhoGas_);
        }
};


} // End namespace cfdDem
} // End namespace Foam

#endif
