#!/bin/bash
# Fetch the OpenFOAM v1912 source package that matches Debian's binaries, build
# wmake's helpers and the lnInclude header folders, so that coupling/ compiles
# with wmake against the shared libraries in /usr/lib.
#
# Usage: openfoam-source.sh CACHE_DIR     (the tree lands in CACHE_DIR/OpenFOAM-v1912)
set -euo pipefail
cache="$(mkdir -p "$1" && cd "$1" && pwd)"
tree="$cache/OpenFOAM-v1912"
stamp="$cache/.ready"

if [ -f "$stamp" ] && [ -f "$tree/etc/bashrc" ]; then
    echo "setup: OpenFOAM v1912 source tree ready at $tree"
    exit 0
fi

# A deb-src entry for the mirror the machine already uses for bookworm.
src_list=/etc/apt/sources.list.d/cfddem-openfoam-src.sources
if ! apt-get indextargets --format '$(CREATED_BY)' 2>/dev/null | grep -qx Sources; then
    [ "$(id -u)" -eq 0 ] || { echo "setup: need root to add a deb-src entry" >&2; exit 1; }
    mirror="$(apt-get indextargets --format '$(REPO_URI) $(RELEASE)' 'Created-By: Packages' \
              | awk '$2 == "bookworm" { print $1; exit }')"
    [ -n "$mirror" ] || mirror="http://deb.debian.org/debian/"
    cat > "$src_list" <<SRC
Types: deb-src
URIs: $mirror
Suites: bookworm
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
    echo "setup: added deb-src entry for $mirror"
    apt-get update -q
fi

version="$(dpkg-query -W -f='${Version}' libopenfoam)"
echo "setup: fetching OpenFOAM source $version (matches libopenfoam)"
rm -rf "$cache"/openfoam-* "$tree"
(cd "$cache" && apt-get source -q "openfoam=$version")
srcdir="$(cd "$cache" && ls -d openfoam-*/ | head -n 1)"
ln -sfn "${srcdir%/}" "$tree"

# wmake's helpers (wmkdepend, dirToString, lemon) and the header symlink folders.
(
    set +eu
    . "$tree/etc/bashrc" WM_MPLIB=SYSTEMOPENMPI WM_LABEL_SIZE=32 WM_PRECISION_OPTION=DP
    set -e
    "$WM_DIR/src/Allmake"
    cd "$WM_PROJECT_DIR" && wmakeLnIncludeAll src > /dev/null
)
touch "$stamp"
echo "setup: OpenFOAM v1912 source tree ready at $tree"
