/*---------------------------------------------------------------------------*\
Application
    liggghtsHelloFoam

Description
    Toolchain check for the CFD-DEM coupling: reads an OpenFOAM mesh, creates
    one LIGGGHTS instance on the same MPI communicator, runs a LIGGGHTS input
    script (which inserts particles and runs DEM steps), advances the gas by
    one implicit diffusion step on the mesh, and reports per-rank cell and
    particle counts.

    The mesh bounding box and the OpenFOAM processor count are handed to the
    script as LIGGGHTS variables (xlo xhi ylo yhi zlo zhi nprocs), so a box
    decomposition can be aligned with the mesh decomposition.

Usage
    mpirun -np 2 liggghtsHelloFoam -parallel [-dem in.liggghts]

Output (parsed by tests/test_toolchain.py)
    [rank] hello: rank R cells C particles P
    hello: total cells C particles P natoms N

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"

#include <mpi.h>

#include "lammps.h"
#include "input.h"
#include "atom.h"
#include "library.h"

#include <string>
#include <vector>

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

int main(int argc, char *argv[])
{
    argList::addNote
    (
        "Toolchain check: OpenFOAM mesh + LIGGGHTS on one communicator"
    );
    argList::addOption("dem", "file", "LIGGGHTS input script (in.liggghts)");

    #include "setRootCase.H"
    #include "createTime.H"
    #include "createMesh.H"

    // Without -parallel OpenFOAM leaves MPI alone, but LIGGGHTS needs it.
    int mpiInitialised = 0;
    MPI_Initialized(&mpiInitialised);
    if (!mpiInitialised)
    {
        MPI_Init(nullptr, nullptr);
    }

    const fileName demScript =
        runTime.globalPath()/args.opt<fileName>("dem", "in.liggghts");
    if (!isFile(demScript))
    {
        FatalErrorInFunction
            << "LIGGGHTS input script not found: " << demScript
            << exit(FatalError);
    }

    // Global mesh bounds (boundBox reduces over ranks by default)
    const boundBox bb(mesh.points());

    auto num = [](scalar x) { return std::to_string(double(x)); };
    std::vector<std::string> demArgs
    {
        "liggghts",
        "-log", (runTime.globalPath()/"log.liggghts"),
        "-screen", "none",
        "-var", "xlo", num(bb.min().x()), "-var", "xhi", num(bb.max().x()),
        "-var", "ylo", num(bb.min().y()), "-var", "yhi", num(bb.max().y()),
        "-var", "zlo", num(bb.min().z()), "-var", "zhi", num(bb.max().z()),
        "-var", "nprocs", std::to_string(Pstream::nProcs())
    };
    std::vector<char*> demArgv;
    for (std::string& s : demArgs)
    {
        demArgv.push_back(&s[0]);
    }

    auto* lmp = new LAMMPS_NS::LAMMPS
    (
        int(demArgv.size()), demArgv.data(), MPI_COMM_WORLD
    );
    lmp->input->file(demScript.c_str());

    // One gas step: implicit diffusion of a passive scalar on the mesh, just
    // to prove that the finite-volume library assembles and solves here.
    volScalarField T
    (
        IOobject("T", runTime.timeName(), mesh),
        mesh,
        dimensionedScalar("T", dimless, 1.0),
        zeroGradientFvPatchScalarField::typeName
    );
    T.primitiveFieldRef() = mesh.C().component(vector::Y);
    const dimensionedScalar DT("DT", dimArea/dimTime, 1e-5);

    ++runTime;
    solve(fvm::ddt(T) - fvm::laplacian(DT, T));

    const label nCells = mesh.nCells();
    const label nParticles = lmp->atom->nlocal;
    Pout<< "hello: rank " << Pstream::myProcNo()
        << " cells " << nCells
        << " particles " << nParticles << endl;

    const label nCellsTotal = returnReduce(nCells, sumOp<label>());
    const label nParticlesTotal = returnReduce(nParticles, sumOp<label>());
    const int natoms = lammps_get_natoms(lmp);

    Info<< "hello: total cells " << nCellsTotal
        << " particles " << nParticlesTotal
        << " natoms " << natoms << endl;

    delete lmp;

    if (!mpiInitialised && !Pstream::parRun())
    {
        MPI_Finalize();
    }

    Info<< "End" << endl;
    return 0;
}


// ************************************************************************* //
