#!/usr/bin/env bash
# Builds cfqm and runs the surface quad-mesh benchmark (ours vs Gmsh 4.8 on the same triangle meshes: bench
# surfaces and public ones), prints its table.
# usage: scripts/benchmark_surface_mesh.sh [build_dir] [--quick] [--only NAME,...]
#   build_dir  default: build-bench (configured in Release if missing)
#   --quick    the small bench surfaces only (plus every public one)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build-bench}"
shift || true
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" --target cfqm -j2 >/dev/null
py=/usr/bin/python3; [ -x "$py" ] || py=python3
"$py" "$root/benchmark/bench_surface_mesh.py" "$build/bin/cfqm" "$@"
