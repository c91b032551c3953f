#include "boxCellLocator.H"
#include "volFields.H"

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::cfdDem::boxCellLocator::boxCellLocator(const fvMesh& mesh)
:
    bounds_(mesh.points(), true),
    n_(Zero),
    delta_(Zero),
    globalToLocal_()
{
    // Cell size from the smallest cell extent seen on any rank.
    vector delta(GREAT, GREAT, GREAT);
    const pointField& pts = mesh.points();
    for (const labelList& cp : mesh.cellPoints())
    {
        boundBox cb(pts, cp, false);
        delta = min(delta, cb.span());
        break;
    }
    reduce(delta, minOp<vector>());

    const vector span = bounds_.span();
    for (direction d = 0; d < 3; ++d)
    {
        n_[d] = label(std::round(span[d]/delta[d]));
        delta_[d] = span[d]/n_[d];
    }

    const label nGlobal = n_.x()*n_.y()*n_.z();
    if (returnReduce(mesh.nCells(), sumOp<label>()) != nGlobal)
    {
        FatalErrorInFunction
            << "mesh is not a uniform box: " << n_ << " cells of " << delta_
            << " expected, " << returnReduce(mesh.nCells(), sumOp<label>())
            << " found" << exit(FatalError);
    }

    globalToLocal_.setSize(nGlobal, -1);
    const vectorField& C = mesh.C().primitiveField();
    forAll(C, celli)
    {
        const label g = globalCell(C[celli]);
        // The centre must sit at the middle of its (i, j, k) box.
        const label i = g % n_.x();
        const label j = (g / n_.x()) % n_.y();
        const label k = g / (n_.x()*n_.y());
        const point expected
        (
            bounds_.min().x() + (i + 0.5)*delta_.x(),
            bounds_.min().y() + (j + 0.5)*delta_.y(),
            bounds_.min().z() + (k + 0.5)*delta_.z()
        );
        if (mag(expected - C[celli]) > 1e-6*mag(delta_) || globalToLocal_[g] >= 0)
        {
            FatalErrorInFunction
                << "mesh is not a uniform box: cell " << celli << " centre "
                << C[celli] << " expected " << expected
                << exit(FatalError);
        }
        globalToLocal_[g] = celli;
    }

    Info<< "boxCellLocator: " << n_ << " cells of " << delta_ << " in "
        << bounds_ << endl;
}

// ************************************************************************* //
