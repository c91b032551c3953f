/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::runningTotals

Description
    Named cumulative sums of a coupled run (heat and mass exchanged, enthalpy
    carried through the boundary) that continue across a restart. They are
    written with every gas time folder to <time>/uniform/runningTotals (each
    rank its own copy, processorN/<time>/uniform/ in parallel: the values are
    global sums, the same on every rank) and read back from the start time's
    folder, so that the cumulative columns of monitors/thermal.csv run from
    t = 0 through a resume instead of starting again at zero.

    The file holds exactly the names the solver asks for: an unknown or a
    missing name in a file that is read is an error.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_runningTotals_H
#define cfdDem_runningTotals_H

#include "regIOobject.H"
#include "fvMesh.H"
#include "wordList.H"
#include "scalarList.H"

namespace Foam
{
namespace cfdDem
{

class runningTotals
:
    public regIOobject
{
    const wordList names_;
    scalarList values_;

    label index(const word& name) const;

public:

    TypeName("runningTotals");

    //- Zero totals, or those of the start time's uniform/runningTotals
    runningTotals(const fvMesh& mesh, const wordList& names);

    virtual ~runningTotals() = default;

    //- The total of a name (FatalError for a name not given to the constructor)
    scalar& operator[](const word& name);
    scalar operator[](const word& name) const;

    virtual bool readData(Istream& is);
    virtual bool writeData(Ostream& os) const;
};

} // End namespace cfdDem
} // End namespace Foam

#endif
