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
    Prints on every rank (Pout: "[rank] ..." in parallel; 17 digits)

        W <id> <owned 0|1> <x y z of the cell centre> <share>   per (particle, cell)
        V <x y z of the cell centre> <deposited volume> <cell volume>   cells with volume
        T <sum of owned particle volumes> <sum of deposited volumes>   this rank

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

    Pout.precision(17);
    for (label p = 0; p < weights.nParticles(); ++p)
    {
        for (label k = weights.begin(p); k < weights.end(p); ++k)
        {
            const point& c = C[weights.cell(k)];
            Pout<< "W " << id[p] << ' ' << label(p < dem.nLocal()) << ' '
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
            Pout<< "V " << c.x() << ' ' << c.y() << ' ' << c.z() << ' '
                << solid[celli] << ' ' << V[celli] << nl;
        }
    }
    scalar owned = 0;
    for (label p = 0; p < dem.nLocal(); ++p)
    {
        owned += sphereVolume(p);
    }
    Pout<< "T " << owned << ' ' << sum(solid) << nl << flush;
    return 0;
}

// ************************************************************************* //
