#!/usr/bin/env bash
# Makes `pvbatch` able to run ParaView Python scripts (postprocess/render_frame.py) on Debian 12.
#
# Debian's python3-paraview conflicts with python3-vtk9, which libvtk9-dev (needed to build sinter-post)
# depends on: both install a `vtkmodules` Python package. So this script installs the `paraview`
# package (pvbatch; it coexists with libvtk9-dev) and unpacks python3-paraview of the same version into
# a private folder instead of installing it:
#
#   scripts/install-paraview.sh [PREFIX]        (default PREFIX: /opt/sinter-paraview; run as root)
#
# postprocess/render then runs pvbatch with PYTHONPATH=PREFIX/usr/lib/python3/dist-packages.
set -euo pipefail

prefix=${1:-/opt/sinter-paraview}
site=$prefix/usr/lib/python3/dist-packages

if ! command -v pvbatch > /dev/null; then
  [[ $(id -u) -eq 0 ]] || { echo "install-paraview: run as root to install the paraview package" >&2; exit 1; }
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends paraview
fi
version=$(dpkg-query -W -f='${Version}' paraview)
if [[ -f $site/paraview/simple.py && $(cat "$prefix/VERSION" 2> /dev/null) == "$version" ]]; then
  echo "install-paraview: ParaView $version Python modules present in $prefix"
  exit 0
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
id _apt > /dev/null 2>&1 && chown _apt "$work" # apt-get download fetches as user _apt
(cd "$work" && apt-get download -q "python3-paraview=$version")
rm -rf "$prefix"
mkdir -p "$prefix"
dpkg-deb -x "$work"/python3-paraview_*.deb "$prefix"
echo "$version" > "$prefix/VERSION"
echo "install-paraview: ParaView $version Python modules unpacked into $prefix"
echo "install-paraview: pvbatch needs PYTHONPATH=$site (postprocess/render sets it)"
