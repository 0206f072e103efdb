#!/usr/bin/env bash
# The README's second command: installs what is missing, builds, and runs the test suite with ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_dependencies.sh
mkdir -p build
bash scripts/build.sh
cd build
ctest --output-on-failure -j"$(nproc)"
