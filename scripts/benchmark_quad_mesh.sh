#!/usr/bin/env bash
# Builds and runs the quad-mesh benchmark (ours vs Gmsh 4.8 on the paper's planar domains), prints its table.
# usage: scripts/benchmark_quad_mesh.sh [build_dir] [--quick]
#   build_dir  default: build-bench (configured in Release if missing)
#   --quick    one size per domain instead of two
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build-bench}"
shift || true
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" --target bench_quad_mesh -j2 >/dev/null
py=/usr/bin/python3; [ -x "$py" ] || py=python3
"$py" "$root/benchmark/bench_quad_mesh.py" "$build/bin/bench_quad_mesh" "$@"
