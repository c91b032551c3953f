#include "particleThermalExchange.H"
#include "mathematicalConstants.H"

namespace
{
    inline Foam::scalar sphereVolume(Foam::scalar r)
    {
        return 4.0/3.0*Foam::constant::mathematical::pi*r*r*r;
    }

    //- (1 - e^-x)/x, accurate for small x
    inline Foam::scalar expFactor(Foam::scalar x)
    {
        return x < 1e-6 ? 1 - 0.5*x + x*x/6 : -std::expm1(-x)/x;
    }

    const char* const thermalFix = "cfdThermal";
}


// * * * * * * * * * * * * * * * * Constructors  * * * * * * * * * * * * * * //

Foam::cfdDem::particleThermalExchange::particleThermalExchange
(
    liggghtsBridge& dem,
    const particleCellWeights& weights,
    const heatTransferModel& heatTransfer,
    const adsorptionModel* adsorption,
    scalar kGas,
    scalar muGas,
    scalar cpParticle,
    scalar Tstd
)
:
    dem_(dem),
    weights_(weights),
    heatTransfer_(heatTransfer),
    adsorption_(adsorption),
    kGas_(kGas),
    muGas_(muGas),
    cpParticle_(cpParticle),
    Tstd_(Tstd),
    particleEnthalpy_(0),
    particleMass_(0),
    meanLoading_(0),
    meanTemperature_(0),
    heatToGas_(0),
    massAdsorbed_(0),
    nParticles_(0)
{
    if (!dem_.scalarProperty("temperature"))
    {
        FatalErrorInFunction
            << "the LIGGGHTS script must define the per-particle temperature: "
            << "fix temperature all property/atom temperature scalar yes no no <T0>"
            << exit(FatalError);
    }
    if (adsorption_ && !dem_.scalarProperty("loading"))
    {
        FatalErrorInFunction
            << "adsorption needs the per-particle loading: "
            << "fix loading all property/atom loading scalar yes no no 0"
            << exit(FatalError);
    }
    // Owner values (hA_eff, T_p, dm) for the ghost copies that deposit on
    // neighbouring ranks' cells
    dem_.command
    (
        std::string("fix ") + thermalFix + " all property/atom " + thermalFix
      + " vector no yes no 0 0 0"
    );
    dem_.command("run 0 post no");
    sumUp();
}


// * * * * * * * * * * * * * Private Member Functions  * * * * * * * * * * * //

void Foam::cfdDem::particleThermalExchange::interpolate
(
    const UPtrList<const scalarField>& fields
)
{
    double** acc = dem_.accum();
    const label nf = fields.size();
    for (label p = 0; p < weights_.nParticles(); ++p)
    {
        double* row = acc[p];
        for (int k = 0; k < liggghtsBridge::nAccum; ++k) row[k] = 0;
        for (label k = weights_.begin(p); k < weights_.end(p); ++k)
        {
            const label c = weights_.cell(k);
            const scalar w = weights_.share(k);
            for (label f = 0; f < nf; ++f)
            {
                row[f] += w*fields[f][c];
            }
        }
    }
    dem_.sumAccumToOwners();
}


void Foam::cfdDem::particleThermalExchange::sumUp()
{
    const label n = dem_.nLocal();
    const double* T = dem_.scalarProperty("temperature");
    const double* q = adsorption_ ? dem_.scalarProperty("loading") : nullptr;
    const double* m = dem_.rmass();
    scalarList s(5, Zero);
    for (label p = 0; p < n; ++p)
    {
        s[0] += m[p]*cpParticle_*(T[p] - Tstd_);
        s[1] += m[p];
        s[2] += q ? q[p] : 0;
        s[3] += T[p];
        s[4] += 1;
    }
    Pstream::listCombineGather(s, plusEqOp<scalar>());
    Pstream::listCombineScatter(s);
    particleEnthalpy_ = s[0];
    particleMass_ = s[1];
    nParticles_ = s[4];
    meanLoading_ = s[4] > 0 ? s[2]/s[4] : 0;
    meanTemperature_ = s[4] > 0 ? s[3]/s[4] : 0;
}


// * * * * * * * * * * * * * * * Member Functions  * * * * * * * * * * * * * //

void Foam::cfdDem::particleThermalExchange::prepare
(
    const volScalarField& eps,
    const volVectorField& U,
    const volScalarField& T,
    const volScalarField& rho,
    const volScalarField& Cp,
    const volScalarField* Y,
    scalar dt,
    volScalarField& H,
    volScalarField& HTp,
    volScalarField& Sm
)
{
    const label nLocal = dem_.nLocal();
    const scalarField Ux(U.primitiveField().component(vector::X));
    const scalarField Uy(U.primitiveField().component(vector::Y));
    const scalarField Uz(U.primitiveField().component(vector::Z));
    {
        UPtrList<const scalarField> f(7);
        f.set(0, &eps.primitiveField());
        f.set(1, &Ux);
        f.set(2, &Uy);
        f.set(3, &Uz);
        f.set(4, &T.primitiveField());
        f.set(5, &rho.primitiveField());
        f.set(6, &Cp.primitiveField());
        interpolate(f);
    }

    double** acc = dem_.accum();
    const double* const* v = dem_.v();
    const double* r = dem_.radius();
    const double* m = dem_.rmass();
    const double* Tp = dem_.scalarProperty("temperature");
    double** out = dem_.vectorProperty(thermalFix);

    hAeff_.setSize(nLocal);
    dm_.setSize(nLocal, Zero);
    qNew_.setSize(nLocal, Zero);
    for (label p = 0; p < nLocal; ++p)
    {
        const double* a = acc[p];
        const scalar slip = Foam::sqrt
        (
            sqr(a[1] - v[p][0]) + sqr(a[2] - v[p][1]) + sqr(a[3] - v[p][2])
        );
        const scalar d = 2*r[p];
        const scalar epsP = min(max(a[0], scalar(0)), scalar(1));
        const scalar Re = epsP*a[5]*slip*d/muGas_;
        const scalar Pr = a[6]*muGas_/kGas_;
        const scalar h = heatTransfer_.Nu(epsP, Re, Pr)*kGas_/d;
        const scalar hA = h*constant::mathematical::pi*d*d;
        const scalar x = hA*dt/(m[p]*cpParticle_);
        hAeff_[p] = hA*expFactor(x);
    }

    if (adsorption_)
    {
        UPtrList<const scalarField> f(1);
        f.set(0, &Y->primitiveField());
        interpolate(f);
        const double* q = dem_.scalarProperty("loading");
        for (label p = 0; p < nLocal; ++p)
        {
            const scalar Yp = min(max(acc[p][0], scalar(0)), scalar(1));
            qNew_[p] = max(q[p], adsorption_->advance(q[p], Tp[p], Yp, dt));
            dm_[p] = m[p]/(1 + q[p])*(qNew_[p] - q[p]);
        }
    }

    for (label p = 0; p < nLocal; ++p)
    {
        out[p][0] = hAeff_[p];
        out[p][1] = Tp[p];
        out[p][2] = dm_[p];
    }
    dem_.forwardCommProperty(thermalFix);

    const scalarField& V = H.mesh().V().field();
    scalarField& HI = H.primitiveFieldRef();
    scalarField& HTpI = HTp.primitiveFieldRef();
    scalarField& SmI = Sm.primitiveFieldRef();
    HI = Zero;
    HTpI = Zero;
    SmI = Zero;
    weights_.deposit(HI, [&](label p) { return out[p][0]; });
    weights_.deposit(HTpI, [&](label p) { return out[p][0]*out[p][1]; });
    weights_.deposit(SmI, [&](label p) { return -out[p][2]/dt; });
    HI /= V;
    HTpI /= V;
    SmI /= V;
    H.correctBoundaryConditions();
    HTp.correctBoundaryConditions();
    Sm.correctBoundaryConditions();
}


void Foam::cfdDem::particleThermalExchange::updateParticles
(
    const volScalarField& Tgas,
    const volScalarField& he,
    scalar dt
)
{
    {
        UPtrList<const scalarField> f(2);
        f.set(0, &Tgas.primitiveField());
        f.set(1, &he.primitiveField());
        interpolate(f);
    }
    const label nLocal = dem_.nLocal();
    double** acc = dem_.accum();
    const double* r = dem_.radius();
    double* m = dem_.rmass();
    double* rhoP = dem_.density();
    double* Tp = dem_.scalarPropertyRef("temperature");
    double* q = adsorption_ ? dem_.scalarPropertyRef("loading") : nullptr;
    const scalar dH = adsorption_ ? adsorption_->heatOfAdsorption() : 0;

    scalar heat = 0;
    scalar mass = 0;
    for (label p = 0; p < nLocal; ++p)
    {
        const scalar Tg = acc[p][0];
        const scalar hg = acc[p][1];
        const scalar Qdt = hAeff_[p]*dt*(Tp[p] - Tg);
        const scalar Hp =
            m[p]*cpParticle_*(Tp[p] - Tstd_) - Qdt + dm_[p]*(hg - dH);
        heat += Qdt;
        if (q)
        {
            mass += dm_[p];
            m[p] += dm_[p];
            rhoP[p] = m[p]/sphereVolume(r[p]);
            q[p] = qNew_[p];
        }
        Tp[p] = Tstd_ + Hp/(m[p]*cpParticle_);
    }
    heatToGas_ = returnReduce(heat, sumOp<scalar>());
    massAdsorbed_ = returnReduce(mass, sumOp<scalar>());
    sumUp();
}

// ************************************************************************* //
