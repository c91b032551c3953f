/*---------------------------------------------------------------------------*\
Application
    dragModelTest

Description
    Unit test of the run-time selected drag laws (tests/test_drag_models.py):
    constructs the model named by -dragModel through dragModel::New, exactly
    as the solvers do from couplingProperties, and prints one line

        K <eps> <slip> <K_p>

    per (eps, slip) pair of the -eps and -slip lists (all pairs), K_p in kg/s
    with 17 significant digits. Needs no case: the dictionary is built here;
    -coeffs adds an empty <dragModel>Coeffs dictionary to it (a law without
    coefficients must refuse it).

Usage
    dragModelTest -dragModel GidaspowBlended -rho 1.2 -mu 1.8e-5 -d 1e-3 \
        -eps '(0.6 0.8 0.95)' -slip '(0.1 1)'

\*---------------------------------------------------------------------------*/

#include "argList.H"
#include "IOstreams.H"
#include "scalarList.H"
#include "dragModel.H"

using namespace Foam;

int main(int argc, char *argv[])
{
    argList::addNote("Print K_p of a drag law for lists of eps and slip");
    argList::noParallel();
    argList::noBanner();
    argList::addOption("dragModel", "name", "drag law (dragModel keyword)");
    argList::addOption("rho", "value", "gas density (kg/m^3)");
    argList::addOption("mu", "value", "gas dynamic viscosity (Pa s)");
    argList::addOption("d", "value", "particle diameter (m)");
    argList::addOption("eps", "list", "gas volume fractions");
    argList::addOption("slip", "list", "slip speeds |u - v| (m/s)");
    argList::addBoolOption("coeffs", "add an empty <dragModel>Coeffs dictionary");

    argList args(argc, argv);
    for (const word opt : {"dragModel", "rho", "mu", "d", "eps", "slip"})
    {
        if (!args.found(opt))
        {
            FatalErrorInFunction << "missing -" << opt << exit(FatalError);
        }
    }

    const word model(args.get<word>("dragModel"));
    dictionary couplingDict;
    couplingDict.add("dragModel", model);
    if (args.found("coeffs"))
    {
        couplingDict.add(word(model + "Coeffs"), dictionary());
    }
    const scalar rho = args.get<scalar>("rho");
    const scalar d = args.get<scalar>("d");

    autoPtr<cfdDem::dragModel> drag
    (
        cfdDem::dragModel::New(couplingDict, rho, args.get<scalar>("mu"))
    );

    const scalarList epsList(args.getList<scalar>("eps"));
    const scalarList slipList(args.getList<scalar>("slip"));

    Sout.precision(17);
    for (const scalar eps : epsList)
    {
        for (const scalar slip : slipList)
        {
            Sout<< "K " << eps << ' ' << slip << ' '
                << drag->K(eps, slip, d, 1) << nl;
        }
    }
    Sout<< flush;
    return 0;
}

// ************************************************************************* //
