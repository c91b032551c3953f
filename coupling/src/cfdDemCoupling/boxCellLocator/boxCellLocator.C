#include "boxCellLocator.H"
#include "volFields.H"

// * * * * * * * * * * * * * * * Local Functions * * * * * * * * * * * * * * //

namespace
{

//- Sorted copy of values with entries closer than tol merged (first kept)
Foam::scalarList mergedSorted(Foam::scalarList values, Foam::scalar tol)
{
    using namespace Foam;
    std::sort(values.begin(), values.end());
    DynamicList<scalar> merged(values.size());
    for (const scalar v : values)
    {
        if (merged.empty() || v - merged.last() > tol)
        {
            merged.append(v);
        }
    }
    return scalarList(std::move(merged));
}


//- Index of the entry of sorted f within tol of s, -1 if none
Foam::label matchFace(const Foam::scalarList& f, Foam::scalar s, Foam::scalar tol)
{
    const auto it = std::lower_bound(f.cbegin(), f.cend(), s - tol);
    if (it != f.cend() && *it <= s + tol)
    {
        return Foam::label(it - f.cbegin());
    }
    return -1;
}

} // End anonymous namespace


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::cfdDem::boxCellLocator::boxCellLocator(const fvMesh& mesh)
:
    bounds_(mesh.points(), true),
    faces_(),
    n_(Zero),
    globalToLocal_()
{
    const pointField& pts = mesh.points();
    const labelListList& cellPts = mesh.cellPoints();

    // Local cell boxes; the merge tolerance is a small part of the smallest
    // cell extent anywhere (blockMesh writes block-interface points once,
    // so equal faces differ by round-off only).
    List<boundBox> cellBox(mesh.nCells());
    scalar minExtent = GREAT;
    forAll(cellPts, celli)
    {
        cellBox[celli] = boundBox(pts, cellPts[celli], false);
        minExtent = min(minExtent, cmptMin(cellBox[celli].span()));
    }
    reduce(minExtent, minOp<scalar>());
    const scalar tol = 1e-6*minExtent;

    // Every cell is an axis-aligned box: exactly 8 points, each one of the
    // 8 corners of the cell's bounding box.
    label notBox = -1;
    forAll(cellPts, celli)
    {
        const boundBox& cb = cellBox[celli];
        const labelList& cp = cellPts[celli];
        unsigned corners = 0;
        bool ok = (cp.size() == 8);
        for (const label pointi : cp)
        {
            if (!ok) break;
            unsigned code = 0;
            for (direction d = 0; d < 3; ++d)
            {
                const scalar s = pts[pointi][d];
                if (mag(s - cb.max()[d]) <= tol)
                {
                    code |= (1u << d);
                }
                else if (mag(s - cb.min()[d]) > tol)
                {
                    ok = false;
                }
            }
            corners |= (1u << code);
        }
        if (!ok || corners != 0xFFu)
        {
            notBox = celli;
            break;
        }
    }
    if (returnReduce(notBox >= 0, orOp<bool>()))
    {
        FatalErrorInFunction
            << "mesh is not a box grid: ";
        if (notBox >= 0)
        {
            FatalError
                << "cell " << notBox << " (points "
                << UIndirectList<point>(pts, cellPts[notBox]) << ")";
        }
        else
        {
            FatalError << "a cell on another rank";
        }
        FatalError
            << " is not an axis-aligned box with 8 corners"
            << exit(FatalError);
    }

    // Global face coordinates per direction: the merged cell-box bounds of
    // all ranks (each rank contributes its own few distinct values).
    for (direction d = 0; d < 3; ++d)
    {
        scalarList local(2*mesh.nCells());
        forAll(cellBox, celli)
        {
            local[2*celli] = cellBox[celli].min()[d];
            local[2*celli + 1] = cellBox[celli].max()[d];
        }
        List<scalarList> all(Pstream::nProcs());
        all[Pstream::myProcNo()] = mergedSorted(local, tol);
        Pstream::gatherList(all);
        Pstream::scatterList(all);
        DynamicList<scalar> joined;
        for (const scalarList& l : all)
        {
            joined.append(l);
        }
        faces_[d] = mergedSorted(scalarList(std::move(joined)), tol);
        n_[d] = faces_[d].size() - 1;
    }

    const label nGlobal = n_.x()*n_.y()*n_.z();
    const label nTotal = returnReduce(mesh.nCells(), sumOp<label>());
    if (nTotal != nGlobal)
    {
        FatalErrorInFunction
            << "mesh is not a tensor-product box grid: the cell faces give "
            << n_ << " = " << nGlobal << " cells, the mesh has " << nTotal
            << exit(FatalError);
    }

    // Each cell spans exactly one interval per direction; each (i, j, k) once
    globalToLocal_.setSize(nGlobal, -1);
    labelList held(nGlobal, 0);
    label bad = -1;
    forAll(cellBox, celli)
    {
        const boundBox& cb = cellBox[celli];
        label ijk[3];
        for (direction d = 0; d < 3; ++d)
        {
            const label lo = matchFace(faces_[d], cb.min()[d], tol);
            const label hi = matchFace(faces_[d], cb.max()[d], tol);
            ijk[d] = (lo >= 0 && hi == lo + 1) ? lo : -1;
        }
        if (ijk[0] < 0 || ijk[1] < 0 || ijk[2] < 0)
        {
            bad = celli;
            break;
        }
        const label g = ijk[0] + n_.x()*(ijk[1] + n_.y()*ijk[2]);
        // The lookup of the centre must give the cell back
        if (globalCell(cb.centre()) != g)
        {
            bad = celli;
            break;
        }
        globalToLocal_[g] = celli;
        ++held[g];
    }
    Pstream::listCombineGather(held, plusEqOp<label>());
    Pstream::listCombineScatter(held);
    const bool notOneToOne = held.found(0);
    if (returnReduce(bad >= 0, orOp<bool>()) || notOneToOne)
    {
        FatalErrorInFunction
            << "mesh is not a tensor-product box grid: ";
        if (bad >= 0)
        {
            FatalError
                << "cell " << bad << " " << cellBox[bad]
                << " does not span one interval of the face lists";
        }
        else
        {
            FatalError
                << "some (i, j, k) cells are missing or held twice";
        }
        FatalError << exit(FatalError);
    }

    Info<< "boxCellLocator: " << n_ << " cells in " << bounds_ << ", widths";
    const char* axis = "xyz";
    for (direction d = 0; d < 3; ++d)
    {
        scalar lo = GREAT, hi = 0;
        for (label i = 0; i < n_[d]; ++i)
        {
            const scalar w = faces_[d][i + 1] - faces_[d][i];
            lo = min(lo, w);
            hi = max(hi, w);
        }
        Info<< " " << axis[d] << " [" << lo << ", " << hi << "]";
    }
    Info<< endl;
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

bool Foam::cfdDem::boxCellLocator::uniform(direction d) const
{
    const scalarList& f = faces_[d];
    const scalar w = (f.last() - f.first())/n_[d];
    for (label i = 0; i < n_[d]; ++i)
    {
        if (mag(f[i + 1] - f[i] - w) > 1e-9*w) return false;
    }
    return true;
}

// ************************************************************************* //
