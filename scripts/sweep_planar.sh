#!/usr/bin/env bash
# Robustness sweep of the planar pipeline (separatrices, blocks, quads) over the example, bench and public
# inputs at several sizes, plus rotated copies of the .poly examples. One line per run, tab-separated:
#   input  size  rc  blocks.valid  #singularities(interior)  irregular_interior  message
# Usage: scripts/sweep_planar.sh [CFQM] [OUTDIR] [--quick]   (--quick: no large.msh)
set -u
CFQM=${1:-build-rob/bin/cfqm}
OUT=${2:-/tmp/cfqm_sweep}
QUICK=${3:-}
TIMEOUT=${CFQM_SWEEP_TIMEOUT:-600}
DATA=examples/Cross_field_quad_meshing/data
BENCH=/work/shared/data/bench/planar
PUB=/work/shared/data/public/planar
mkdir -p "$OUT"

run() { # input size(or "-") tag
  local in=$1 size=$2 tag=$3 sz=()
  [ "$size" != "-" ] && sz=(--size "$size")
  local base="$OUT/$tag"
  timeout "$TIMEOUT" "$CFQM" mesh "$in" -o "$base.msh" --svg "$base.svg" --report "$base.json" "${sz[@]}" --quiet 2> "$base.err"
  local rc=$?
  python3 - "$base.json" "$base.err" "$in" "$size" "$rc" <<'PY'
import json, sys
rep, err, inp, size, rc = sys.argv[1:]
try: r = json.load(open(rep))
except Exception: r = {}
msg = (r.get("error") or {}).get("message", "") or open(err).read().strip().replace("\n", " ")
b = r.get("blocks", {}); q = r.get("quad_mesh", {})
ns = sum(1 for s in r.get("singularities", []) if not s.get("on_boundary"))
valid = b.get("valid", "-")
flag = "OK" if rc == "0" and valid is True and q.get("irregular_interior_vertices", -1) == q.get("interior_singularities", -2) else "FAIL"
print("\t".join([flag, inp, size, rc, str(valid), str(ns), str(q.get("irregular_interior_vertices", "-")), msg[:300]]), flush=True)
PY
}

rotate_poly() { # in out degrees
  python3 - "$1" "$2" "$3" <<'PY'
import sys, math
src, dst, deg = sys.argv[1], sys.argv[2], float(sys.argv[3])
c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
lines = open(src).read().split("\n")
out, i = [], 0
def data(l): return l.split("#")[0].split()
# vertex section: first non-comment line is "n dim attrs markers", then n lines "id x y ..."
while i < len(lines) and not data(lines[i]): out.append(lines[i]); i += 1
hdr = data(lines[i]); n = int(hdr[0]); out.append(lines[i]); i += 1
k = 0
while k < n:
    d = data(lines[i])
    if d:
        x, y = float(d[1]), float(d[2])
        d[1], d[2] = repr(c * x - s * y), repr(s * x + c * y)
        out.append(" ".join(d)); k += 1
    else: out.append(lines[i])
    i += 1
# holes section (last block with 2 coordinates per line after the segments): rotate the hole points too
rest = lines[i:]
j = 0
while j < len(rest) and not data(rest[j]): j += 1
m = int(data(rest[j])[0]); j += 1; k = 0
while k < m:
    if data(rest[j]): k += 1
    j += 1
while j < len(rest) and not data(rest[j]): j += 1
if j < len(rest):
    h = int(data(rest[j])[0]); j += 1; k = 0
    while k < h and j < len(rest):
        d = data(rest[j])
        if d:
            x, y = float(d[1]), float(d[2])
            d[1], d[2] = repr(c * x - s * y), repr(s * x + c * y)
            rest[j] = " ".join(d); k += 1
        j += 1
open(dst, "w").write("\n".join(out + rest))
PY
}

for s in 0.1 0.07 0.05 0.035 0.025; do run $DATA/plate4holes.poly $s plate4holes_$s; done
for s in 0.1 0.07 0.05 0.035 0.025 0.02; do run $DATA/disk.poly $s disk_$s; done
for s in 0.1 0.05 0.025; do run $DATA/lshape.poly $s lshape_$s; done
for g in $BENCH/*/; do
  n=$(basename "$g")
  run "$g/small.msh" - ${n}_small
  for s in 0.05 0.025; do run "$g/small.msh" $s ${n}_small_$s; done
done
for p in triangle/A.poly triangle/double_hex3.poly triangle/face.poly cgal/fish.poly common-3d-test-models/woody.obj Directional/flatmesh.off; do
  run "$PUB/$p" - pub_$(basename "$p" | tr . _)
done
for f in plate4holes disk lshape; do
  rotate_poly $DATA/$f.poly "$OUT/${f}_rot30.poly" 30
  for s in 0.05 0.025; do run "$OUT/${f}_rot30.poly" $s ${f}_rot30_$s; done
done
if [ "$QUICK" != "--quick" ]; then
  for g in $BENCH/*/; do run "$g/large.msh" - $(basename "$g")_large; done
fi
