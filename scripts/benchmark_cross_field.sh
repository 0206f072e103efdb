#!/usr/bin/env bash
# Builds and runs the cross-field benchmark, prints its table.
# usage: scripts/benchmark_cross_field.sh [build_dir] [max_triangles]
#   build_dir      default: build-bench (configured in Release if missing)
#   max_triangles  default: 150000 (the 1M meshes need ~minutes and several GiB)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build-bench}"
max="${2:-150000}"
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" --target bench_cross_field -j2 >/dev/null
echo "Cross field (Ginzburg-Landau, CR edges, Newton) vs one Cholesky factorisation+solve of the real CR Laplacian"
echo "field_s: compute_cross_field wall time; floor_s: analyse+factorise+solve of K (interior edges); ratio = field_s/floor_s"
echo "peak: VmHWM increase during compute_cross_field"
"$build/bin/bench_cross_field" "$max"
