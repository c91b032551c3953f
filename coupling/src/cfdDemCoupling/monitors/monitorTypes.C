/*---------------------------------------------------------------------------*\
Description
    The monitor types of harness/RUN_FOLDER.md. Columns (box k from 0,
    particle type t from 1):
      gasVolumeFraction   time,eps_0,eps_1,...      cell-volume weighted mean
                                                    of eps over the cells whose
                                                    centre lies in the box
      particleVelocity    time,n_0,ux_0,uy_0,uz_0,...  particles whose centre
                                                    lies in the box
      particleTypeHeight  time,n_1,ymean_1,...      types 1..max type present
                                                    at start
      particleScalarMean  time,n,mean_<field>       a per-atom scalar
                                                    (LIGGGHTS property/atom)
    A mean over nothing is nan.

\*---------------------------------------------------------------------------*/

#include "couplingMonitor.H"
#include "addToRunTimeSelectionTable.H"
#include "dictionaryKeys.H"

namespace Foam
{
namespace cfdDem
{

namespace
{
    inline scalar meanOrNan(scalar sum, scalar n)
    {
        return n > 0 ? sum/n : std::numeric_limits<scalar>::quiet_NaN();
    }

    inline bool inBox(const boundBox& b, const double* x)
    {
        return b.contains(point(x[0], x[1], x[2]));
    }
}


// * * * * * * * * * * * * * * gasVolumeFraction * * * * * * * * * * * * * * //

class gasVolumeFraction : public couplingMonitor
{
    List<labelList> cells_;

public:

    TypeName("gasVolumeFraction");

    gasVolumeFraction(const word& name, const dictionary& dict, const monitorContext& ctx)
    :
        couplingMonitor(name, dict, ctx)
    {
        checkKeys(dict, allowedKeys({"boxes"}));
        const List<boundBox> boxes(readBoxes(dict));
        const vectorField& C = ctx.mesh.C().primitiveField();
        cells_.setSize(boxes.size());
        forAll(boxes, k)
        {
            DynamicList<label> in;
            forAll(C, c)
            {
                if (boxes[k].contains(C[c])) in.append(c);
            }
            cells_[k].transfer(in);
        }
    }

    wordList columns() const
    {
        wordList c(cells_.size());
        forAll(c, k) c[k] = "eps_" + Foam::name(k);
        return c;
    }

    scalarList values() const
    {
        const scalarField& V = ctx_.mesh.V().field();
        const scalarField& eps = ctx_.eps.primitiveField();
        scalarList sums(2*cells_.size(), Zero);
        forAll(cells_, k)
        {
            for (const label c : cells_[k])
            {
                sums[2*k] += eps[c]*V[c];
                sums[2*k + 1] += V[c];
            }
        }
        Pstream::listCombineGather(sums, plusEqOp<scalar>());
        Pstream::listCombineScatter(sums);
        scalarList v(cells_.size());
        forAll(v, k) v[k] = meanOrNan(sums[2*k], sums[2*k + 1]);
        return v;
    }
};

defineTypeNameAndDebug(gasVolumeFraction, 0);
addToRunTimeSelectionTable(couplingMonitor, gasVolumeFraction, dictionary);


// * * * * * * * * * * * * * * particleVelocity * * * * * * * * * * * * * * * //

class particleVelocity : public couplingMonitor
{
    List<boundBox> boxes_;

public:

    TypeName("particleVelocity");

    particleVelocity(const word& name, const dictionary& dict, const monitorContext& ctx)
    :
        couplingMonitor(name, dict, ctx),
        boxes_()
    {
        checkKeys(dict, allowedKeys({"boxes"}));
        boxes_ = readBoxes(dict);
    }

    wordList columns() const
    {
        wordList c;
        forAll(boxes_, k)
        {
            const word s(Foam::name(k));
            c.append(wordList{"n_" + s, "ux_" + s, "uy_" + s, "uz_" + s});
        }
        return c;
    }

    scalarList values() const
    {
        const liggghtsBridge& dem = ctx_.dem;
        const double* const* x = dem.x();
        const double* const* v = dem.v();
        scalarList sums(4*boxes_.size(), Zero);
        for (label p = 0; p < dem.nLocal(); ++p)
        {
            forAll(boxes_, k)
            {
                if (!inBox(boxes_[k], x[p])) continue;
                sums[4*k] += 1;
                for (int d = 0; d < 3; ++d) sums[4*k + 1 + d] += v[p][d];
            }
        }
        Pstream::listCombineGather(sums, plusEqOp<scalar>());
        Pstream::listCombineScatter(sums);
        scalarList out(sums.size());
        forAll(boxes_, k)
        {
            out[4*k] = sums[4*k];
            for (int d = 1; d < 4; ++d)
            {
                out[4*k + d] = meanOrNan(sums[4*k + d], sums[4*k]);
            }
        }
        return out;
    }
};

defineTypeNameAndDebug(particleVelocity, 0);
addToRunTimeSelectionTable(couplingMonitor, particleVelocity, dictionary);


// * * * * * * * * * * * * * * particleTypeHeight  * * * * * * * * * * * * * //

class particleTypeHeight : public couplingMonitor
{
    label nTypes_;

public:

    TypeName("particleTypeHeight");

    particleTypeHeight(const word& name, const dictionary& dict, const monitorContext& ctx)
    :
        couplingMonitor(name, dict, ctx),
        nTypes_(0)
    {
        checkKeys(dict, allowedKeys({}));
        // Particle types: 1..the largest type present (a wall-only material
        // type that no particle carries is not a particle type).
        const int* type = ctx.dem.type();
        for (label p = 0; p < ctx.dem.nLocal(); ++p)
        {
            nTypes_ = max(nTypes_, label(type[p]));
        }
        reduce(nTypes_, maxOp<label>());
    }

    wordList columns() const
    {
        wordList c;
        for (label t = 1; t <= nTypes_; ++t)
        {
            c.append(wordList{"n_" + Foam::name(t), "ymean_" + Foam::name(t)});
        }
        return c;
    }

    scalarList values() const
    {
        const liggghtsBridge& dem = ctx_.dem;
        const double* const* x = dem.x();
        const int* type = dem.type();
        scalarList sums(2*nTypes_, Zero);
        for (label p = 0; p < dem.nLocal(); ++p)
        {
            const label t = type[p] - 1;
            if (t < 0 || t >= nTypes_) continue;
            sums[2*t] += 1;
            sums[2*t + 1] += x[p][1];
        }
        Pstream::listCombineGather(sums, plusEqOp<scalar>());
        Pstream::listCombineScatter(sums);
        scalarList out(sums.size());
        for (label t = 0; t < nTypes_; ++t)
        {
            out[2*t] = sums[2*t];
            out[2*t + 1] = meanOrNan(sums[2*t + 1], sums[2*t]);
        }
        return out;
    }
};

defineTypeNameAndDebug(particleTypeHeight, 0);
addToRunTimeSelectionTable(couplingMonitor, particleTypeHeight, dictionary);


// * * * * * * * * * * * * * * particleScalarMean  * * * * * * * * * * * * * //

class particleScalarMean : public couplingMonitor
{
    word field_;

public:

    TypeName("particleScalarMean");

    particleScalarMean(const word& name, const dictionary& dict, const monitorContext& ctx)
    :
        couplingMonitor(name, dict, ctx),
        field_(dict.get<word>("field"))
    {
        checkKeys(dict, allowedKeys({"field"}));
        if (!ctx.dem.scalarProperty(field_))
        {
            FatalIOErrorInFunction(dict)
                << "monitor " << name << ": no per-particle scalar '" << field_
                << "' (a LIGGGHTS fix property/atom " << field_
                << " scalar ...) in the DEM script" << exit(FatalIOError);
        }
    }

    wordList columns() const
    {
        return wordList{"n", "mean_" + field_};
    }

    scalarList values() const
    {
        const liggghtsBridge& dem = ctx_.dem;
        const double* f = dem.scalarProperty(field_);
        scalarList sums(2, Zero);
        for (label p = 0; p < dem.nLocal(); ++p)
        {
            sums[0] += 1;
            sums[1] += f[p];
        }
        Pstream::listCombineGather(sums, plusEqOp<scalar>());
        Pstream::listCombineScatter(sums);
        return scalarList{sums[0], meanOrNan(sums[1], sums[0])};
    }
};

defineTypeNameAndDebug(particleScalarMean, 0);
addToRunTimeSelectionTable(couplingMonitor, particleScalarMean, dictionary);

} // End namespace cfdDem
} // End namespace Foam

// ************************************************************************* //
