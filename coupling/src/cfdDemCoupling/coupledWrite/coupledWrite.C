#include "coupledWrite.H"
#include "liggghtsBridge.H"
#include "OFstream.H"
#include "IFstream.H"
#include "OSspecific.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

const Foam::word Foam::cfdDem::writeCompleteMarker("writeComplete");

const Foam::word Foam::cfdDem::gasStepFile("gasStepControl");


Foam::fileName Foam::cfdDem::restartFile(const word& timeName)
{
    return "dem/restart/" + timeName + ".restart";
}


void Foam::cfdDem::writeCoupledTime
(
    Time& runTime,
    liggghtsBridge& dem,
    const scalar freeDeltaT
)
{
    // 1. DEM first: atomic, and every rank waits for it (the bridge's barrier)
    dem.writeRestart(restartFile(runTime.timeName()));

    // 2. Gas fields of this rank
    runTime.write();

    const fileName uniformDir(runTime.timePath()/"uniform");
    mkDir(uniformDir);
    {
        // 17 digits: the restart reads back the same double
        OFstream os(uniformDir/gasStepFile);
        os.precision(17);
        os  << "// free-running gas step (cfdDem::gasStepControl) after t = "
            << runTime.timeName() << "; a resumed run starts from it" << nl;
        os.writeEntry("freeDeltaT", freeDeltaT);
    }
    // 3. This rank's gas folder is complete
    OFstream marker(uniformDir/writeCompleteMarker);
    marker
        << "gas fields of time " << runTime.timeName() << " and "
        << restartFile(runTime.timeName()).c_str() << " complete" << nl;
    marker.flush();
}


Foam::scalar Foam::cfdDem::startFreeDeltaT(const Time& runTime)
{
    const fileName file(runTime.timePath()/"uniform"/gasStepFile);
    if (runTime.value() > 0 && isFile(file))
    {
        IFstream is(file);
        const scalar dt = dictionary(is).get<scalar>("freeDeltaT");
        Info<< "Free-running gas step " << dt << " from " << file << endl;
        return dt;
    }
    return runTime.deltaTValue();
}


// ************************************************************************* //
