/*---------------------------------------------------------------------------*\
Description
    The shared box decomposition (coupling/README.md, "Parallel design"): OpenFOAM `simple`
    with n = (px py pz) and LIGGGHTS `processors px py pz` on the same box,
    so that each particle's cell is on the particle's own rank and only a
    halo (LIGGGHTS ghosts) crosses ranks.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_parallelSetup_H
#define cfdDem_parallelSetup_H

#include "fvMesh.H"
#include "IFstream.H"
#include "labelVector.H"
#include "volFields.H"
#include "liggghtsBridge.H"

namespace Foam
{
namespace cfdDem
{

//- (px py pz) from system/decomposeParDict; (1 1 1) in a serial run
inline labelVector readProcessorGrid(const fileName& caseDir)
{
    if (!Pstream::parRun())
    {
        return labelVector(1, 1, 1);
    }
    const fileName file(caseDir/"system"/"decomposeParDict");
    IFstream is(file);
    if (!is.good())
    {
        FatalErrorInFunction << "cannot read " << file << exit(FatalError);
    }
    const dictionary dict(is);
    const word method(dict.get<word>("method"));
    if (method != "simple")
    {
        FatalIOErrorInFunction(dict)
            << "decomposition method " << method << ": the coupling needs "
            << "'simple' (a box grid shared with LIGGGHTS)"
            << exit(FatalIOError);
    }
    const dictionary& coeffs =
        dict.found("simpleCoeffs") ? dict.subDict("simpleCoeffs") : dict.subDict("coeffs");
    const labelVector n(coeffs.get<labelVector>("n"));
    if (n.x()*n.y()*n.z() != Pstream::nProcs())
    {
        FatalIOErrorInFunction(dict)
            << "decomposeParDict n " << n << " does not match "
            << Pstream::nProcs() << " ranks" << exit(FatalIOError);
    }
    return n;
}


//- Fatal error unless every local cell lies in this rank's LIGGGHTS sub-box
inline void checkAlignedDecomposition(const fvMesh& mesh, const liggghtsBridge& dem)
{
    const boundBox sub(dem.subBox());
    const vectorField& C = mesh.C().primitiveField();
    label bad = 0;
    for (const point& c : C)
    {
        if (!sub.contains(c)) ++bad;
    }
    if (returnReduce(bad, sumOp<label>()) > 0)
    {
        FatalErrorInFunction
            << "OpenFOAM and LIGGGHTS decompositions are not aligned: "
            << returnReduce(bad, sumOp<label>()) << " cells lie outside their "
            << "rank's LIGGGHTS sub-box. Use decomposeParDict method simple "
            << "with n = the LIGGGHTS processors grid, a cell count divisible "
            << "by n, and the particles.data box equal to the mesh box."
            << exit(FatalError);
    }
}

} // End namespace cfdDem
} // End namespace Foam

#endif
