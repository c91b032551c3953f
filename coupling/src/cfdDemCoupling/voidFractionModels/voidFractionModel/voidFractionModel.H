/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::voidFractionModel

Description
    Run-time selectable deposition kernel: for a particle (centre, radius) it
    gives the share w_pc of the particle that falls in each cell c of this
    rank. Over all ranks the shares of one particle sum to one, which makes
    the deposition of volume and momentum exactly conservative. The same
    weights are used to interpolate cell fields to the particle (see
    particleCellWeights), so the momentum exchange balances by construction.

    Selected by `voidFractionModel <name>;` in couplingProperties; a model
    that has parameters reads them from `<name>Coeffs`.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_voidFractionModel_H
#define cfdDem_voidFractionModel_H

#include "dictionary.H"
#include "DynamicList.H"
#include "runTimeSelectionTables.H"
#include "autoPtr.H"
#include "boxCellLocator.H"

namespace Foam
{
namespace cfdDem
{

class voidFractionModel
{
protected:

        const boxCellLocator& locator_;


public:

    TypeName("voidFractionModel");

    declareRunTimeSelectionTable
    (
        autoPtr,
        voidFractionModel,
        dictionary,
        (const dictionary& couplingDict, const boxCellLocator& locator),
        (couplingDict, locator)
    );


    // Constructors

        voidFractionModel(const boxCellLocator& locator)
        :
            locator_(locator)
        {}

        //- Select by the couplingProperties keyword voidFractionModel
        static autoPtr<voidFractionModel> New
        (
            const dictionary& couplingDict,
            const boxCellLocator& locator
        );


    virtual ~voidFractionModel() = default;


    // Member functions

        //- Append this rank's cells overlapped by the particle and their
        //  shares of it (shares over all ranks sum to 1)
        virtual void weights
        (
            const point& centre,
            scalar radius,
            DynamicList<label>& cells,
            DynamicList<scalar>& shares
        ) const = 0;
};


} // End namespace cfdDem
} // End namespace Foam

#endif
