#!/usr/bin/env bash
# Installs the Debian packages sccflow needs (when run as root and something is missing) and builds
# it in ./build (Release). Usage: bash scripts/sh/setup.sh [extra cmake options]
# python3-matplotlib and python3-h5py are for scripts/plot/ (and its ctest plot.scripts). With
# SCC_SETUP_VIZ=1 also ParaView, Xvfb and ffmpeg for scripts/paraview/ (about 1 GB).
set -euo pipefail
cd "$(dirname "$0")/../.."
packages=(cmake g++ make liblua5.4-dev lua5.4 libeigen3-dev libsuitesparse-dev libcgal-dev libhdf5-dev doctest-dev libhypre-dev mpi-default-dev
          python3-matplotlib python3-h5py)
if [ "${SCC_SETUP_VIZ:-0}" = 1 ]; then packages+=(paraview python3-paraview xvfb ffmpeg); fi
missing=()
for p in "${packages[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -eq 0 ]; then SUDO=""; else SUDO="sudo"; fi
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y "${missing[@]}"
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build build -j"$(nproc)"
