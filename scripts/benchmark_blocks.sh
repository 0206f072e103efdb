#!/usr/bin/env bash
# Builds and runs the block-decomposition benchmark, prints its table.
# usage: scripts/benchmark_blocks.sh [build_dir] [max_triangles]
#   build_dir      default: build-bench (configured in Release if missing)
#   max_triangles  default: 150000 (1000000 adds the ~1M-triangle meshes: minutes and several GiB for the field)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build-bench}"
max="${2:-150000}"
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" --target bench_blocks -j2 >/dev/null
echo "Block decomposition vs cross field (target: decomposition under 10 % of the field time)"
echo "field_s: compute_cross_field; tracing_s: trace_separatrices; graph_s: build_block_decomposition; ratio = (tracing_s + graph_s) / field_s"
"$build/bin/bench_blocks" "$max"
