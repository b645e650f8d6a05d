#!/usr/bin/env bash
# Install the Debian 12 packages LinkFEM needs, only those that are missing.
set -euo pipefail
pkgs=(build-essential cmake pkg-config petsc-dev libeigen3-dev libmetis-dev libhdf5-openmpi-dev
      libopenmpi-dev openmpi-bin libgtest-dev zlib1g-dev python3 python3-numpy python3-matplotlib python3-h5py
      python3-vtk9 libxdmf3 voro++-dev)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then exit 0; fi
echo "Installing missing packages: ${missing[*]}"
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
