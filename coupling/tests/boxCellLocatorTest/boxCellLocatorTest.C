/*---------------------------------------------------------------------------*\
Application
    boxCellLocatorTest

Description
    Unit test of cfdDem::boxCellLocator (tests/test_box_cell_locator.py):
    builds the locator on the case's mesh (serial, or the decomposed mesh
    with -parallel), exactly as the solvers do, and prints

        N <nx> <ny> <nz>                          (master)
        F <d> <uniform 0|1> <face coordinates>    (master, d = 0 1 2)
        [rank] P <index> <global cell> <local cell> <x y z of the local cell's centre>

    one P line per point of -points and rank (gathered on the master in rank
    order, so that lines of different ranks cannot interleave); local -1 and centre (0 0 0) when the cell is not on this rank.
    17 significant digits.

Usage
    boxCellLocatorTest -case box -points '((0.1 0.2 0.3) (-1 0 0))'

\*---------------------------------------------------------------------------*/

#include "fvCFD.H"
#include "boxCellLocator.H"
#include "OStringStream.H"
#include "rankOrderedOutput.H"


int main(int argc, char *argv[])
{
    argList::addNote("Look up points with the box-grid cell locator");
    argList::noBanner();
    argList::addOption("points", "list", "points to look up, ((x y z) ...)");

    #include "setRootCase.H"
    #include "createTime.H"
    #include "createMesh.H"

    const pointField pts(args.getList<point>("points"));

    const cfdDem::boxCellLocator locator(mesh);

    Sout.precision(17);
    if (Pstream::master())
    {
        Sout<< "N " << locator.nCells().x() << ' ' << locator.nCells().y()
            << ' ' << locator.nCells().z() << nl;
        for (direction d = 0; d < 3; ++d)
        {
            Sout<< "F " << label(d) << ' ' << label(locator.uniform(d));
            for (const scalar f : locator.faces(d))
            {
                Sout<< ' ' << f;
            }
            Sout<< nl;
        }
        Sout<< flush;
    }
    // Lines of all ranks gathered to the master, so that they cannot interleave
    OStringStream os;
    os.precision(17);
    forAll(pts, i)
    {
        const label local = locator.localCell(pts[i]);
        const point c = local >= 0 ? mesh.C()[local] : point::zero;
        os  << '[' << Pstream::myProcNo() << "] P " << i << ' '
            << locator.globalCell(pts[i]) << ' ' << local << ' '
            << c.x() << ' ' << c.y() << ' ' << c.z() << nl;
    }
    printInRankOrder(os.str());
    return 0;
}

// ************************************************************************* //
