/*---------------------------------------------------------------------------*\
Application
    depositionTest

Description
    Unit test of the deposition weights (tests/test_deposition.py): starts
    LIGGGHTS on the case's in.liggghts through cfdDem::liggghtsBridge,
    selects the deposition kernel through voidFractionModel::New (divided,
    optional -nRadial/-nAngular as dividedCoeffs), builds
    cfdDem::particleCellWeights for the owned and ghost particles, and
    deposits the particle volumes, as momentumExchange::depositVolume does.
    Prints, gathered on the master in rank order (17 digits)

        [rank] W <id> <owned 0|1> <x y z of the cell centre> <share>   per (particle, cell)
        [rank] V <x y z of the cell centre> <deposited volume> <cell volume>   cells with volume
        [rank] T <sum of owned particle volumes> <sum of deposited volumes>   this rank

Usage
    depositionTest -case box [-parallel] [-nRadial 10 -nAngular 200]

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "mathematicalConstants.H"
#include "boxCellLocator.H"
#include "voidFractionModel.H"
#include "particleCellWeights.H"
#include "liggghtsBridge.H"
#include "parallelSetup.H"
#include "OStringStream.H"
#include "rankOrderedOutput.H"


int main(int argc, char *argv[])
{
    argList::addNote("Deposition weights of the particles of in.liggghts");
    argList::noBanner();
    argList::addOption("nRadial", "n", "dividedCoeffs nRadial");
    argList::addOption("nAngular", "n", "dividedCoeffs nAngular");

    #include "setRootCase.H"
    #include "createTime.H"
    #include "createMesh.H"

    fileName caseDir(runTime.globalPath());
    caseDir.toAbsolute();

    dictionary couplingDict;
    couplingDict.add("voidFractionModel", word("divided"));
    if (args.found("nRadial") || args.found("nAngular"))
    {
        dictionary coeffs;
        coeffs.add("nRadial", args.opt<label>("nRadial", 3));
        coeffs.add("nAngular", args.opt<label>("nAngular", 20));
        couplingDict.add("dividedCoeffs", coeffs);
    }

    const cfdDem::boxCellLocator locator(mesh);
    autoPtr<cfdDem::voidFractionModel> kernel
    (
        cfdDem::voidFractionModel::New(couplingDict, locator)
    );
    cfdDem::liggghtsBridge dem
    (
        caseDir, "in.liggghts", cfdDem::readProcessorGrid(caseDir), "none"
    );
    cfdDem::checkAlignedDecomposition(mesh, dem);

    cfdDem::particleCellWeights weights;
    weights.build(dem, kernel());

    const vectorField& C = mesh.C().primitiveField();
    const scalarField& V = mesh.V().field();
    const double* r = dem.radius();
    const int* id = dem.id();
    auto sphereVolume = [&](label p)
    {
        return 4.0/3.0*constant::mathematical::pi*r[p]*r[p]*r[p];
    };

    // Lines of all ranks gathered to the master, so that they cannot interleave
    OStringStream os;
    os.precision(17);
    const word prefix("[" + Foam::name(Pstream::myProcNo()) + "] ");
    for (label p = 0; p < weights.nParticles(); ++p)
    {
        for (label k = weights.begin(p); k < weights.end(p); ++k)
        {
            const point& c = C[weights.cell(k)];
            os  << prefix << "W " << id[p] << ' ' << label(p < dem.nLocal()) << ' '
                << c.x() << ' ' << c.y() << ' ' << c.z() << ' '
                << weights.share(k) << nl;
        }
    }

    scalarField solid(V.size(), Zero);
    weights.deposit(solid, sphereVolume);
    forAll(solid, celli)
    {
        if (solid[celli] > 0)
        {
            const point& c = C[celli];
            os  << prefix << "V " << c.x() << ' ' << c.y() << ' ' << c.z() << ' '
                << solid[celli] << ' ' << V[celli] << nl;
        }
    }
    scalar owned = 0;
    for (label p = 0; p < dem.nLocal(); ++p)
    {
        owned += sphereVolume(p);
    }
    os  << prefix << "T " << owned << ' ' << sum(solid) << nl;

    printInRankOrder(os.str());
    return 0;
}

// ************************************************************************* //
