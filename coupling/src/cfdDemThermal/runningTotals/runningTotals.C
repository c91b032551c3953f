#include "runningTotals.H"
#include "dictionary.H"
#include "Time.H"
#include <limits>

// * * * * * * * * * * * * * * Static Data Members * * * * * * * * * * * * * //

namespace Foam
{
namespace cfdDem
{
    defineTypeNameAndDebug(runningTotals, 0);
}
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::cfdDem::runningTotals::runningTotals
(
    const fvMesh& mesh,
    const wordList& names
)
:
    regIOobject
    (
        IOobject
        (
            "runningTotals",
            mesh.time().timeName(),
            "uniform",
            mesh,
            IOobject::READ_IF_PRESENT,
            IOobject::AUTO_WRITE
        )
    ),
    names_(names),
    values_(names.size(), Zero)
{
    if (typeHeaderOk<runningTotals>(true))
    {
        readData(readStream(typeName));
        close();
        Info<< "Running totals restored from " << objectPath() << nl;
    }
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::label Foam::cfdDem::runningTotals::index(const word& name) const
{
    const label i = names_.find(name);
    if (i < 0)
    {
        FatalErrorInFunction
            << "no running total " << name << "; the totals are " << names_
            << exit(FatalError);
    }
    return i;
}


Foam::scalar& Foam::cfdDem::runningTotals::operator[](const word& name)
{
    return values_[index(name)];
}


Foam::scalar Foam::cfdDem::runningTotals::operator[](const word& name) const
{
    return values_[index(name)];
}


bool Foam::cfdDem::runningTotals::readData(Istream& is)
{
    const dictionary dict(is);
    for (const word& key : dict.toc())
    {
        if (!names_.found(key))
        {
            FatalIOErrorInFunction(dict)
                << "unknown running total " << key << "; the solver keeps "
                << names_ << exit(FatalIOError);
        }
    }
    forAll(names_, i)
    {
        values_[i] = dict.get<scalar>(names_[i]);
    }
    return !is.bad();
}


bool Foam::cfdDem::runningTotals::writeData(Ostream& os) const
{
    // Full precision: a restart continues the sums from these digits
    const label precision = os.precision
    (
        std::numeric_limits<double>::max_digits10
    );
    forAll(names_, i)
    {
        os.writeEntry(names_[i], values_[i]);
    }
    os.precision(precision);
    return os.good();
}

// ************************************************************************* //
