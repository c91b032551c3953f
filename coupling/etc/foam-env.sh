# Environment for building and running the coupling against Debian's OpenFOAM v1912.
#
# Source it from bash:   . coupling/etc/foam-env.sh
#
# Debian ships the OpenFOAM libraries in /usr/lib and the binaries in /usr/bin, but
# neither headers nor wmake. `make setup` unpacks the matching source package into
# .cache/openfoam-src/OpenFOAM-v1912 (or $OPENFOAM_SRC); that tree provides wmake,
# its rules and the lnInclude header folders, while linking goes to /usr/lib.

_cfddem_coupling_dir="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd -P)"
_cfddem_repo_dir="$(dirname "$_cfddem_coupling_dir")"
: "${OPENFOAM_SRC:=$_cfddem_repo_dir/.cache/openfoam-src/OpenFOAM-v1912}"

if [ ! -f "$OPENFOAM_SRC/etc/bashrc" ]; then
    echo "foam-env.sh: no OpenFOAM v1912 source tree at $OPENFOAM_SRC; run 'make setup' first" >&2
    return 1 2>/dev/null || exit 1
fi

# The source tree's own bashrc sets WM_* consistently (linux64GccDPInt32Opt,
# SYSTEMOPENMPI, FOAM_MPI=openmpi-system); it may return non-zero on missing
# ThirdParty folders, which we do not use.
# OpenFOAM's scripts are not written for `set -u`; relax it while they run.
_cfddem_saved_opts="$(set +o)"
set +eu
. "$OPENFOAM_SRC/etc/bashrc" WM_MPLIB=SYSTEMOPENMPI WM_LABEL_SIZE=32 WM_PRECISION_OPTION=DP
eval "$_cfddem_saved_opts"

# Link against the Debian shared libraries, not the (unbuilt) source tree.
export FOAM_LIBBIN=/usr/lib
export FOAM_APPBIN=/usr/bin
# Our own binaries and libraries stay inside the repository.
export FOAM_USER_APPBIN="$_cfddem_coupling_dir/platforms/$WM_OPTIONS/bin"
export FOAM_USER_LIBBIN="$_cfddem_coupling_dir/platforms/$WM_OPTIONS/lib"
export PATH="$FOAM_USER_APPBIN:$PATH"
export LD_LIBRARY_PATH="$FOAM_USER_LIBBIN:/usr/lib/openmpi-system:/usr/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"

unset _cfddem_coupling_dir _cfddem_repo_dir _cfddem_saved_opts
