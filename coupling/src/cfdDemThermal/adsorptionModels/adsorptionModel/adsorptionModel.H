/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::adsorptionModel

Description
    Run-time selectable particle-side adsorption law for the loading
        q = m_adsorbed / m_0     (kg adsorbate per kg clean adsorbent)
    A model gives dq/dt from (q, T_p, Y) with Y the gas mole fraction of the
    adsorbing species at the particle, and advances q over a gas step with
    T_p and Y frozen. Selected by `model <name>;` in the `adsorption`
    dictionary of `species` in constant/transportProperties.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_adsorptionModel_H
#define cfdDem_adsorptionModel_H

#include "dictionary.H"
#include "runTimeSelectionTables.H"
#include "autoPtr.H"

namespace Foam
{
namespace cfdDem
{

class adsorptionModel
{
public:

    TypeName("adsorptionModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        adsorptionModel,
        dictionary,
        (const dictionary& dict),
        (dict)
    );

    adsorptionModel() = default;

    static autoPtr<adsorptionModel> New(const dictionary& dict);

    virtual ~adsorptionModel() = default;

    //- Equilibrium loading at gas mole fraction Y
    virtual scalar qe(scalar Y) const = 0;

    //- dq/dt (1/s), >= 0 (no desorption)
    virtual scalar rate(scalar q, scalar Tp, scalar Y) const = 0;

    //- q after dt with T_p and Y frozen
    virtual scalar advance(scalar q, scalar Tp, scalar Y, scalar dt) const = 0;

    //- Heat of adsorption per kg adsorbed (J/kg; negative: exothermic,
    //  -dH dm is released into the particle)
    virtual scalar heatOfAdsorption() const = 0;
};

} // End namespace cfdDem
} // End namespace Foam

#endif
