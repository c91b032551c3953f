/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::heatTransferModel

Description
    Run-time selectable gas-particle heat transfer coefficient. A model
    returns the Nusselt number Nu(eps, Re, Pr) of a particle, with
        Re = eps rho_g |u_g - v_p| d_p / mu_g     (superficial slip)
        Pr = c_p,g mu_g / k_g
    and h = Nu k_g / d_p, Q_p = h pi d_p^2 (T_g - T_p) (Gunn 1978, Int. J. Heat Mass Transfer 21:467; coupling/README.md, "Thermal and reacting coupling").

    Selected by `heatTransferModel <name>;` in the `thermal` dictionary of
    constant/transportProperties; a model with parameters reads
    `<name>Coeffs` there (Gunn has none).

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_heatTransferModel_H
#define cfdDem_heatTransferModel_H

#include "dictionary.H"
#include "runTimeSelectionTables.H"
#include "autoPtr.H"

namespace Foam
{
namespace cfdDem
{

class heatTransferModel
{
public:

    TypeName("heatTransferModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        heatTransferModel,
        dictionary,
        (const dictionary& thermalDict),
        (thermalDict)
    );

    heatTransferModel() = default;

    static autoPtr<heatTransferModel> New(const dictionary& thermalDict);

    virtual ~heatTransferModel() = default;

    //- Nusselt number for gas volume fraction eps, particle Reynolds
    //  number Re (superficial slip) and gas Prandtl number Pr
    virtual scalar Nu(scalar eps, scalar Re, scalar Pr) const = 0;
};

} // End namespace cfdDem
} // End namespace Foam

#endif
