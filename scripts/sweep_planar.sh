#!/usr/bin/env bash
# Robustness sweep of the planar pipeline (separatrices, blocks, quads) over the example, bench and public
# inputs at several sizes, Gmsh ellipses at finer sizes (when gmsh is installed), the large bench meshes, and
# rotated copies of the .poly examples. One line per run, tab-separated:
#   verdict  input  size  rc  blocks.valid  #singularities(interior)  irregular_interior  quadcheck  message
# verdict OK needs: exit 0, a valid decomposition, irregular interior vertices = interior singularities, and (when
# /work/shared/tools/quadcheck.py is there) quadcheck's verdict "qc:ok": all quads, conforming (manifold, consistently
# oriented, as many components as the domain), no inverted/degenerate/non-convex quad, boundary within h/10 of the input's,
# area within 1e-3, quadcheck's interior irregular count = the singularities, boundary irregular vertices only at
# input corners, eta min >= 0.47, mean >= 0.93, fraction above 0.9 >= 0.8, mean at least TFI's (better, unless TFI is already exact).
# Usage: scripts/sweep_planar.sh [CFQM] [OUTDIR] [--quick]   (--quick: no large.msh, no fine Gmsh ellipses)
set -u
CFQM=${1:-build/bin/cfqm}
OUT=${2:-/tmp/cfqm_sweep}
QUICK=${3:-}
TIMEOUT=${CFQM_SWEEP_TIMEOUT:-600}
DATA=examples/Cross_field_quad_meshing/data
BENCH=/work/shared/data/bench/planar
PUB=/work/shared/data/public/planar
QC=/work/shared/tools/quadcheck.py
mkdir -p "$OUT"

run() { # input size(or "-") tag
  local in=$1 size=$2 tag=$3 sz=()
  [ "$size" != "-" ] && sz=(--size "$size")
  local base="$OUT/$tag"
  rm -f "$base.msh" "$base.json" "$base.qc.json"
  timeout "$TIMEOUT" "$CFQM" mesh "$in" -o "$base.msh" --svg "$base.svg" --report "$base.json" "${sz[@]}" --quiet 2> "$base.err"
  local rc=$?
  if [ -f "$QC" ] && [ -f "$base.msh" ]; then
    local dom="$in"
    case "$in" in
      *.poly) dom="$base.domain.off"
              "$CFQM" triangulate "$in" -o "$dom" --size "$(python3 -c "import json; print(json.load(open('$base.json'))['parameters']['size'])")" --quiet 2>/dev/null ;;
      *.off|*.obj|*.msh) ;;
      *.mesh|*.xml) dom="$base.domain.off"; "$CFQM" triangulate "$in" -o "$dom" --quiet 2>/dev/null ;;
      *) dom="" ;;
    esac
    python3 "$QC" "$base.msh" ${dom:+--domain "$dom"} --json "$base.qc.json" >/dev/null 2>&1
  fi
  python3 - "$base.json" "$base.err" "$in" "$size" "$rc" "$base.qc.json" <<'PY'
import json, math, sys
rep, err, inp, size, rc, qcf = sys.argv[1:]
try: r = json.load(open(rep))
except Exception: r = {}
msg = (r.get("error") or {}).get("message", "") or open(err).read().strip().replace("\n", " ")
b = r.get("blocks", {}); q = r.get("quad_mesh", {})
ns = sum(1 for s in r.get("singularities", []) if not s.get("on_boundary") and not s.get("cancelled"))  # a cancelled dipole has no vertex
valid = b.get("valid", "-")
ok = rc == "0" and valid is True and q.get("irregular_interior_vertices", -1) == q.get("interior_singularities", -2) == ns
qv = "qc:-"
try: qc = json.load(open(qcf))
except Exception: qc = None
if qc is not None:
    bad = []
    c, t, v, d = qc["counts"], qc["topology"], qc["validity"], qc.get("domain", {})
    if not c["all_quad"]: bad.append("not all quads")
    # one component per connected component of the domain (each is meshed on its own)
    ncomp = r.get("input", {}).get("connected_components", 1)
    if t["nonmanifold_edges"] or t["components"] != ncomp or not t["orientation_consistent"] or t["boundary_vertices_not_deg2"]: bad.append("not conforming")
    if v["inverted_faces"] or v["bad_quads"] or v["nonconvex_quads"] or c["degenerate_faces"]: bad.append("inverted/degenerate")
    h = r.get("parameters", {}).get("size", 0.)
    if d and d.get("boundary_hausdorff", 1e300) > h / 10.: bad.append("boundary %.3g > h/10" % d.get("boundary_hausdorff"))
    if d and abs(d.get("area_rel_diff", 1.)) > 1e-3: bad.append("area %.3g" % d.get("area_rel_diff"))
    if qc["irregular"]["interior_irregular"] != ns: bad.append("interior irregular %d != %d" % (qc["irregular"]["interior_irregular"], ns))
    # boundary irregular vertices only at the input's corners: the boundary irregular count is at most the corners
    if qc["irregular"]["boundary_irregular"] > len(r.get("input", {}).get("corners", [])): bad.append("boundary irregular %d > corners" % qc["irregular"]["boundary_irregular"])
    e = qc["quality"]["eta"]
    if not (e["min"] >= 0.47 and e["mean"] >= 0.93 and e["frac_gt_0_9"] >= 0.8): bad.append("eta %.3f/%.3f/%.3f" % (e["min"], e["mean"], e["frac_gt_0_9"]))
    if q and not q["quality"]["mean"] >= q["quality_before_smoothing"]["mean"] - 1e-12: bad.append("not better than TFI")
    qv = "qc:ok" if not bad else "qc:" + ";".join(bad)
    ok = ok and not bad
print("\t".join(["OK" if ok else "FAIL", inp, size, rc, str(valid), str(ns), str(q.get("irregular_interior_vertices", "-")), qv, msg[:300]]), flush=True)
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
for p in triangle/A.poly triangle/double_hex3.poly triangle/face.poly cgal/fish.poly common-3d-test-models/woody.obj Directional/flatmesh.off \
         mfem/square-disc.mesh mfem/mfem.mesh dolfin/doughnut.xml; do
  run "$PUB/$p" - pub_$(basename "$p" | tr . _)
done
for f in plate4holes disk lshape; do
  rotate_poly $DATA/$f.poly "$OUT/${f}_rot30.poly" 30
  for s in 0.05 0.025; do run "$OUT/${f}_rot30.poly" $s ${f}_rot30_$s; done
done
if [ "$QUICK" != "--quick" ]; then
  if command -v gmsh >/dev/null; then
    for e in e071 e095; do for lc in 0.025 0.015; do
      # the input gets its own name: run() removes $OUT/TAG.msh, its output, before meshing
      gmsh -2 "$BENCH/ellipse_$e/ellipse_$e.geo" -setnumber lc $lc -format msh41 -o "$OUT/input_ellipse_${e}_lc$lc.msh" >/dev/null 2>&1 &&
        run "$OUT/input_ellipse_${e}_lc$lc.msh" - ellipse_${e}_lc$lc
    done; done
  fi
  for g in $BENCH/*/; do run "$g/large.msh" - $(basename "$g")_large; done
fi
