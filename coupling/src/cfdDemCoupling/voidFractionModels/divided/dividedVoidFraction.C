#include "dividedVoidFraction.H"
#include "addToRunTimeSelectionTable.H"
#include "dictionaryKeys.H"
#include "mathematicalConstants.H"

namespace Foam
{
namespace cfdDem
{
    defineTypeNameAndDebug(dividedVoidFraction, 0);
    addToRunTimeSelectionTable
    (
        voidFractionModel,
        dividedVoidFraction,
        dictionary
    );
}
}

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::cfdDem::dividedVoidFraction::dividedVoidFraction
(
    const dictionary& couplingDict,
    const boxCellLocator& locator
)
:
    voidFractionModel(locator),
    offsets_()
{
    label nRadial = 3;
    label nAngular = 20;
    const dictionary* coeffs = couplingDict.findDict(typeName + "Coeffs");
    if (coeffs)
    {
        checkKeys(*coeffs, {"nRadial", "nAngular"});
        coeffs->readIfPresent("nRadial", nRadial);
        coeffs->readIfPresent("nAngular", nAngular);
    }
    if (nRadial < 1 || nAngular < 1)
    {
        FatalIOErrorInFunction(couplingDict)
            << "nRadial and nAngular must be >= 1" << exit(FatalIOError);
    }
    offsets_ = satellites(nRadial, nAngular);
    Info<< "    divided: " << offsets_.size() << " satellite points ("
        << nRadial << " shells x " << nAngular << ")" << endl;
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

Foam::vectorField Foam::cfdDem::dividedVoidFraction::satellites
(
    label nRadial,
    label nAngular
)
{
    using constant::mathematical::pi;
    vectorField pts(nRadial*nAngular);
    const scalar golden = pi*(3.0 - std::sqrt(5.0));
    label k = 0;
    for (label i = 0; i < nRadial; ++i)
    {
        // Volume-median radius of the i-th equal-volume shell
        const scalar r = std::cbrt((i + 0.5)/nRadial);
        const scalar phase = i*golden/nRadial;
        for (label j = 0; j < nAngular; ++j)
        {
            // Fibonacci sphere: equal-area bands in z, golden-angle azimuth
            const scalar z = 1.0 - (2.0*j + 1.0)/nAngular;
            const scalar s = std::sqrt(max(0.0, 1.0 - z*z));
            const scalar a = j*golden + phase;
            // Alternate the pole axis between shells so no axis is favoured
            const vector u(s*std::cos(a), s*std::sin(a), z);
            const vector w =
                (i % 3 == 0) ? u
              : (i % 3 == 1) ? vector(u.z(), u.x(), u.y())
              : vector(u.y(), u.z(), u.x());
            pts[k++] = r*w;
        }
    }
    return pts;
}


void Foam::cfdDem::dividedVoidFraction::weights
(
    const point& centre,
    scalar radius,
    DynamicList<label>& cells,
    DynamicList<scalar>& shares
) const
{
    const label first = cells.size();
    const scalar share = 1.0/offsets_.size();
    for (const vector& u : offsets_)
    {
        const label c = locator_.localCell(centre + radius*u);
        if (c < 0) continue;
        // A sphere covers at most a few cells: a linear search is cheapest.
        label k = first;
        for (; k < cells.size(); ++k)
        {
            if (cells[k] == c) break;
        }
        if (k == cells.size())
        {
            cells.append(c);
            shares.append(share);
        }
        else
        {
            shares[k] += share;
        }
    }
}

// ************************************************************************* //
