#include "coupledWrite.H"
#include "liggghtsBridge.H"
#include "OFstream.H"
#include "OSspecific.H"

// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //

const Foam::word Foam::cfdDem::writeCompleteMarker("writeComplete");


Foam::fileName Foam::cfdDem::restartFile(const word& timeName)
{
    return "dem/restart/" + timeName + ".restart";
}


void Foam::cfdDem::writeCoupledTime(Time& runTime, liggghtsBridge& dem)
{
    // 1. DEM first: atomic, and every rank waits for it (the bridge's barrier)
    dem.writeRestart(restartFile(runTime.timeName()));

    // 2. Gas fields of this rank
    runTime.write();

    // 3. This rank's gas folder is complete
    const fileName uniformDir(runTime.timePath()/"uniform");
    mkDir(uniformDir);
    OFstream marker(uniformDir/writeCompleteMarker);
    marker
        << "gas fields of time " << runTime.timeName() << " and "
        << restartFile(runTime.timeName()).c_str() << " complete" << nl;
    marker.flush();
}

// ************************************************************************* //
