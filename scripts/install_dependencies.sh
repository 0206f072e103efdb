#!/usr/bin/env bash
# Installs what the build needs on Debian 12 (bookworm), skipping packages that are already there.
# Run as root (or with sudo available). Pass --with-gmsh to add Gmsh 4.8.4 and its Python module,
# which the benchmarks run side by side and which some tests use when present.
set -euo pipefail

packages=(cmake make g++ libcgal-dev libeigen3-dev libboost-dev libboost-program-options-dev
          nlohmann-json3-dev libsuitesparse-dev libopenblas0-serial libgmp-dev libmpfr-dev python3)
if [ "${1:-}" = "--with-gmsh" ]; then packages+=(gmsh python3-gmsh); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_dependencies: everything is installed"
  exit 0
fi
echo "install_dependencies: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
