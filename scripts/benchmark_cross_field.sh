#!/usr/bin/env bash
# Builds and runs the cross-field benchmark, prints its table.
# usage: scripts/benchmark_cross_field.sh [build_dir] [max_triangles] [min_triangles] [domain] [verbose]
#   build_dir      default: build-bench (configured in Release if missing)
#   max_triangles  default: 150000 (the 1M meshes need ~minutes and several GiB)
#   min_triangles  default: 0 (e.g. 100000 100000 runs only the ~100k meshes, the target of issue 3)
#   domain         all (default), disk or plate4holes
#   verbose        any value: the solver's log on stderr (Newton steps, CG iterations, time per stage)
# or: scripts/benchmark_cross_field.sh [build_dir] small [shared_dir]
#   the field of each small planar bench mesh (shared_dir/data/bench/planar/*/small.off, shared_dir default
#   ../shared beside the repository), 11 runs each, the median process CPU time, energy and singularities
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build-bench}"
max="${2:-150000}"
min="${3:-0}"
domain="${4:-all}"
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" --target bench_cross_field -j2 >/dev/null
if [ "$max" = small ]; then
  shared="${3:-$root/../shared}"
  for f in "$shared"/data/bench/planar/*/small.off; do "$build/bin/bench_cross_field" --mesh "$f" 11; done
  exit 0
fi
echo "Cross field (Ginzburg-Landau, CR edges, Newton) vs one Cholesky factorisation+solve of the real CR Laplacian"
echo "field_s: compute_cross_field wall time; floor_s: analyse+factorise+solve of K (interior edges); ratio = field_s/floor_s"
echo "cpu_s, fl_cpu_s, cpu_ratio: the same in process CPU time (steadier when other jobs share the cores)"
echo "peak: VmHWM increase during compute_cross_field; target (issue 3): ratio <= 3 and < 1 KiB/tri at ~100k triangles"
"$build/bin/bench_cross_field" "$max" "$min" "$domain" ${5:+"$5"}
