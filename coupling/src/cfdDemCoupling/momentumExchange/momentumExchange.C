#include "momentumExchange.H"
#include "mathematicalConstants.H"
#include "fvcReconstruct.H"
#include "fvcSnGrad.H"

namespace
{
    inline Foam::scalar sphereVolume(Foam::scalar r)
    {
        return 4.0/3.0*Foam::constant::mathematical::pi*r*r*r;
    }
}

// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::cfdDem::momentumExchange::momentumExchange
(
    liggghtsBridge& dem,
    const voidFractionModel& voidFraction,
    const dragModel& drag
)
:
    dem_(dem),
    voidFraction_(voidFraction),
    drag_(drag),
    weights_(),
    Kp_(),
    particleVolume_(0),
    solidVolumeInCells_(0),
    fluidForce_(Zero),
    particleImpulse_(Zero),
    gasImpulse_(Zero)
{}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::cfdDem::momentumExchange::interpolate
(
    const vectorField& vf,
    const scalarField& sf,
    const vectorField& wf
)
{
    double** acc = dem_.accum();
    for (label p = 0; p < weights_.nParticles(); ++p)
    {
        double* row = acc[p];
        for (int k = 0; k < liggghtsBridge::nAccum; ++k) row[k] = 0;
        for (label k = weights_.begin(p); k < weights_.end(p); ++k)
        {
            const label c = weights_.cell(k);
            const scalar w = weights_.share(k);
            row[0] += w*vf[c].x(); row[1] += w*vf[c].y(); row[2] += w*vf[c].z();
            row[3] += w*sf[c];
            row[4] += w*wf[c].x(); row[5] += w*wf[c].y(); row[6] += w*wf[c].z();
        }
    }
    dem_.sumAccumToOwners();
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::cfdDem::momentumExchange::depositVolume(volScalarField& eps)
{
    dem_.updateGhosts();
    weights_.build(dem_, voidFraction_);

    const scalarField& V = eps.mesh().V().field();
    const double* r = dem_.radius();
    scalarField solid(V.size(), Zero);
    weights_.deposit(solid, [&](label p) { return sphereVolume(r[p]); });

    eps.primitiveFieldRef() = 1.0 - solid/V;
    eps.correctBoundaryConditions();

    scalar vp = 0;
    for (label p = 0; p < dem_.nLocal(); ++p) vp += sphereVolume(r[p]);
    particleVolume_ = returnReduce(vp, sumOp<scalar>());
    solidVolumeInCells_ = gSum(solid);
}


void Foam::cfdDem::momentumExchange::updateDrag
(
    const volVectorField& U,
    const volScalarField& eps,
    volScalarField& Ksl,
    volVectorField& KslUp,
    const volScalarField* rho
)
{
    // Slots 4-6 carry (rho, 0, 0) when the local density is wanted
    vectorField rhoSlot(U.size(), Zero);
    if (rho)
    {
        rhoSlot.replace(vector::X, rho->primitiveField());
    }
    interpolate(U.primitiveField(), eps.primitiveField(), rhoSlot);

    const label nLocal = dem_.nLocal();
    double** acc = dem_.accum();
    const double* const* v = dem_.v();
    const double* r = dem_.radius();
    const int* type = dem_.type();
    double* K = dem_.K();
    Kp_.setSize(nLocal);
    for (label p = 0; p < nLocal; ++p)
    {
        const vector slip
        (
            acc[p][0] - v[p][0], acc[p][1] - v[p][1], acc[p][2] - v[p][2]
        );
        Kp_[p] = rho
            ? drag_.K(acc[p][3], mag(slip), 2*r[p], type[p], acc[p][4])
            : drag_.K(acc[p][3], mag(slip), 2*r[p], type[p]);
        K[p] = Kp_[p];
    }
    dem_.sendKToGhosts();

    const scalarField& V = Ksl.mesh().V().field();
    scalarField& KslI = Ksl.primitiveFieldRef();
    vectorField& KslUpI = KslUp.primitiveFieldRef();
    KslI = Zero;
    KslUpI = Zero;
    weights_.deposit(KslI, [&](label p) { return K[p]; });
    weights_.deposit
    (
        KslUpI,
        [&](label p) { return K[p]*vector(v[p][0], v[p][1], v[p][2]); }
    );
    KslI /= V;
    KslUpI /= V;
    Ksl.correctBoundaryConditions();
    KslUp.correctBoundaryConditions();
}


void Foam::cfdDem::momentumExchange::updateForces
(
    const volVectorField& U,
    const volScalarField& eps,
    const volVectorField& gradp
)
{
    interpolate(U.primitiveField(), eps.primitiveField(), gradp.primitiveField());

    const label nLocal = dem_.nLocal();
    double** acc = dem_.accum();
    const double* const* v = dem_.v();
    const double* r = dem_.radius();
    vector force(Zero);
    for (label p = 0; p < nLocal; ++p)
    {
        const vector ug(acc[p][0], acc[p][1], acc[p][2]);
        const vector gradpP(acc[p][4], acc[p][5], acc[p][6]);
        const vector vp(v[p][0], v[p][1], v[p][2]);
        const vector fp = -sphereVolume(r[p])*gradpP;
        dem_.setForce(p, Kp_[p], ug, fp);
        force += Kp_[p]*(ug - vp) + fp;
    }
    fluidForce_ = returnReduce(force, sumOp<vector>());
}


void Foam::cfdDem::momentumExchange::sumImpulses
(
    const fvVectorMatrix& dragEqn,
    const scalar rhoScale,
    const volVectorField& U,
    const volScalarField& p,
    const surfaceScalarField& pressureFaceFactor,
    const scalar dt
)
{
    particleImpulse_ = returnReduce(dem_.fluidImpulse(), sumOp<vector>());

    // (M & U) = (A U - b)/V: the drag term as assembled, with the solved U
    const vectorField drag((dragEqn & U)().primitiveField());
    const vectorField pressure
    (
        fvc::reconstruct
        (
            (1.0 - pressureFaceFactor)*fvc::snGrad(p)*p.mesh().magSf()
        )()
       .primitiveField()
    );
    const scalarField& V = U.mesh().V().field();
    gasImpulse_ = dt*gSum(V*(pressure - rhoScale*drag));
}

// ************************************************************************* //
