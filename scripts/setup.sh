#!/usr/bin/env bash
# Installs the Debian packages this project builds and runs with (as root, with apt-get),
# skipping the ones already present. Safe to run again.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  liggghts libliggghts-dev libvtk9-dev libopenmpi-dev openmpi-bin
  libnanoflann-dev libeigen3-dev libcli11-dev libqhull-dev zlib1g-dev libdeflate-dev
  clang libclang-rt-14-dev libgtest-dev
  gnuplot-nox
  xvfb xauth
  paraview
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages present"
else
  echo "setup: installing ${missing[*]}"
  if [[ $(id -u) -ne 0 ]]; then
    echo "setup: must run as root to install packages (apt-get)" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  # --no-install-recommends: the recommended python3-vtk9 conflicts with paraview.
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# pvbatch's Python modules (python3-paraview conflicts with libvtk9-dev's python3-vtk9): unpacked privately.
"$(dirname "$0")/install-paraview.sh"
