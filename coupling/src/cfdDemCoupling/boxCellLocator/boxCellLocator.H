/*---------------------------------------------------------------------------*\
Class
    Foam::cfdDem::boxCellLocator

Description
    Point-to-cell lookup for a box mesh whose cells form a tensor-product
    grid: per direction a sorted list of cell-face coordinates x_0 < ... <
    x_n (spacing may differ from cell to cell, e.g. a multi-block blockMesh
    whose blocks have different cell widths so that a jet is its own patch),
    and every cell the axis-aligned box [x_i, x_i+1] x [y_j, y_j+1] x
    [z_k, z_k+1]. A point maps to the global cell (i, j, k) by one binary
    search per direction (O(log n)); points outside the box are clamped per
    direction to the first or last interval, which for a box is the nearest
    inside cell. The global cell is then looked up among this rank's cells,
    so the same mapping works serial and decomposed.

    The constructor checks that the mesh really is such a grid and fails
    otherwise: every cell has exactly the 8 corners of its axis-aligned
    bounding box, spans exactly one interval of the global face lists in
    each direction, no (i, j, k) is held twice, and the global cell count is
    n_x n_y n_z. Other meshes need another locator.

\*---------------------------------------------------------------------------*/

#ifndef cfdDem_boxCellLocator_H
#define cfdDem_boxCellLocator_H

#include "fvMesh.H"
#include "boundBox.H"
#include "labelVector.H"

#include <algorithm>

namespace Foam
{
namespace cfdDem
{

class boxCellLocator
{
    // Private data

        //- Global mesh bounds
        boundBox bounds_;

        //- Sorted cell-face coordinates per direction (n_d + 1 values)
        FixedList<scalarList, 3> faces_;

        //- Global cell counts per direction
        labelVector n_;

        //- Global cell index (i + nx (j + ny k)) -> local cell, -1 elsewhere
        labelList globalToLocal_;


    // Private Member Functions

        //- Interval index of coordinate s on axis d, clamped to [0, n_d - 1]
        inline label interval(direction d, scalar s) const
        {
            const scalarList& f = faces_[d];
            // First interior face above s; s on a face belongs to the upper cell
            const label i = label
            (
                std::upper_bound(f.cbegin() + 1, f.cend() - 1, s) - f.cbegin()
            ) - 1;
            return i;
        }


public:

    // Constructors

        explicit boxCellLocator(const fvMesh& mesh);


    // Member functions

        const boundBox& bounds() const { return bounds_; }
        const labelVector& nCells() const { return n_; }

        //- Cell-face coordinates along direction d (n_d + 1 sorted values)
        const scalarList& faces(direction d) const { return faces_[d]; }

        //- True when every cell of direction d has the same width (to 1e-9)
        bool uniform(direction d) const;

        //- Global index of the cell holding p (clamped into the box)
        inline label globalCell(const point& p) const
        {
            return interval(0, p.x())
              + n_.x()*(interval(1, p.y()) + n_.y()*interval(2, p.z()));
        }

        //- Local cell holding p (clamped into the box), -1 if not on this rank
        inline label localCell(const point& p) const
        {
            return globalToLocal_[globalCell(p)];
        }
};


} // End namespace cfdDem
} // End namespace Foam

#endif
