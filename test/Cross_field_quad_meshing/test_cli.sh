#!/usr/bin/env bash
# End-to-end checks of the cfqm program: the commands that exist, the report, the exit status and
# messages on bad input, that a failed run leaves no output behind, and determinism.
#   usage: test_cli.sh PATH/TO/cfqm TEST_DATA_DIR [SHARED_DIR]
set -u
cfqm=$1
data=$2
shared=${3:-}
examples=$(cd "$data/../../../examples/Cross_field_quad_meshing/data" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
passed=0
failed=0

ok()   { passed=$((passed + 1)); echo "ok   - $1"; }
fail() { failed=$((failed + 1)); echo "FAIL - $1"; }

# json_get FILE PYTHON_EXPRESSION_ON_r  -> prints the value
json_get() { python3 -c "import json,sys; r=json.load(open(sys.argv[1])); print($2)" "$1"; }

# expect_success NAME ARGS... : exit status 0
expect_success() {
  local name=$1; shift
  if "$cfqm" "$@" >"$work/out.txt" 2>"$work/err.txt"; then ok "$name"; else fail "$name (exit $?): $(head -3 "$work/err.txt")"; fi
}

# expect_error NAME PATTERN OUTPUT ARGS... : non-zero exit, stderr matches PATTERN (grep -E), one line,
# and OUTPUT (plus any temporary file next to it) does not exist afterwards
expect_error() {
  local name=$1 pattern=$2 output=$3; shift 3
  rm -f "$output"
  "$cfqm" "$@" >"$work/out.txt" 2>"$work/err.txt"
  local status=$?
  local leftovers
  leftovers=$(ls "$(dirname "$output")" | grep -F "$(basename "$output")" || true)
  if [ $status -eq 0 ]; then fail "$name: exit status 0"; return; fi
  if ! grep -Eq "$pattern" "$work/err.txt"; then fail "$name: message '$(cat "$work/err.txt")' lacks /$pattern/"; return; fi
  if [ "$(grep -c 'error' "$work/err.txt")" -ne 1 ]; then fail "$name: not exactly one error line: $(cat "$work/err.txt")"; return; fi
  if [ -n "$leftovers" ]; then fail "$name: left $leftovers behind"; return; fi
  ok "$name"
}

mkdir -p "$work/bad"
# --- help and usage errors ----------------------------------------------------------------------
if "$cfqm" --help | grep -q "triangulate"; then ok "--help lists the commands"; else fail "--help"; fi
if "$cfqm" mesh --help >/dev/null; then ok "cfqm mesh --help exits 0"; else fail "cfqm mesh --help"; fi
expect_error "unknown command" "unknown command 'frobnicate'" "$work/x.msh" frobnicate "$examples/disk.poly" -o "$work/x.msh"
expect_error "no output" "no OUTPUT" "$work/x.msh" triangulate "$examples/disk.poly"
expect_error "missing input file" "nonexistent\.poly" "$work/x.msh" triangulate "$work/nonexistent.poly" -o "$work/x.msh"
expect_error "unknown input extension" "\.xyz" "$work/x.msh" triangulate "$work/input.xyz" -o "$work/x.msh"
expect_error "unknown output extension" "\.png" "$work/x.png" triangulate "$examples/disk.poly" -o "$work/x.png"
expect_error "size zero" "size" "$work/x.msh" triangulate "$examples/disk.poly" -o "$work/x.msh" --size 0
expect_error "negative size" "size" "$work/x.msh" triangulate "$examples/disk.poly" -o "$work/x.msh" --size -1
expect_error "NaN size" "size" "$work/x.msh" triangulate "$examples/disk.poly" -o "$work/x.msh" --size nan
expect_error "size larger than the domain" "larger" "$work/x.msh" triangulate "$examples/disk.poly" -o "$work/x.msh" --size 100
expect_error "bad --boundary" "boundary" "$work/x.msh" field "$examples/disk.poly" -o "$work/x.msh" --boundary sideways
expect_error "mesh with a negative smoothing count" "smoothing" "$work/x.msh" mesh "$examples/disk.poly" -o "$work/x.msh" --smoothing-iterations -2

# --- bad input files ----------------------------------------------------------------------------
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n' >"$work/bad/truncated.off"
printf 'OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n' >"$work/bad/nan.off"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n' >"$work/bad/range.off"
: >"$work/bad/empty.off"
# two triangles far apart: two components
printf 'OFF\n6 2 0\n0 0 0\n1 0 0\n0 1 0\n5 5 0\n6 5 0\n5 6 0\n3 0 1 2\n3 3 4 5\n' >"$work/bad/two.off"
# three triangles on one edge: non-manifold
printf 'OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 -1 0\n0 0 1\n3 0 1 2\n3 1 0 3\n3 0 1 4\n' >"$work/bad/nonmanifold.off"
printf '# crossing segments\n4 2 0 0\n1 0 0\n2 1 1\n3 1 0\n4 0 1\n4 0\n1 1 2\n2 2 3\n3 3 4\n4 4 1\n0\n' >"$work/bad/bowtie.poly"
printf '# truncated\n4 2 0 0\n1 0 0\n2 1 0\n' >"$work/bad/truncated.poly"
for f in truncated.off nan.off range.off empty.off two.off nonmanifold.off bowtie.poly truncated.poly; do
  expect_error "bad input $f" "$f" "$work/x.msh" field "$work/bad/$f" -o "$work/x.msh"
done
expect_error "non-planar mesh to triangulate" "not planar" "$work/x.msh" triangulate "$data/bench/surfaces/sphere/small.off" -o "$work/x.msh"

# --- report on error -----------------------------------------------------------------------------
"$cfqm" field "$work/bad/nan.off" -o "$work/x.msh" --report "$work/err.json" 2>/dev/null
if [ -f "$work/err.json" ] && json_get "$work/err.json" "r['error']['message']" | grep -q "nan.off"; then
  ok "error report names the file"; else fail "error report"; fi

# --- triangulate ----------------------------------------------------------------------------------
expect_success "triangulate plate4holes" triangulate "$examples/plate4holes.poly" -o "$work/plate.msh" --report "$work/plate.json" --svg "$work/plate.svg" --quiet
if [ "$(json_get "$work/plate.json" "r['input']['euler_characteristic']")" = "-3" ] &&
   [ "$(json_get "$work/plate.json" "r['input']['boundary_loops']")" = "5" ] &&
   [ "$(json_get "$work/plate.json" "len(r['input']['corners'])")" = "4" ]; then
  ok "plate4holes report: chi -3, 5 loops, 4 corners"; else fail "plate4holes report: $(cat "$work/plate.json" | head -c 600)"; fi
if [ -s "$work/plate.svg" ] && head -c 400 "$work/plate.svg" | grep -q "<svg"; then ok "svg written"; else fail "svg"; fi
if [ ! -s "$work/err.txt" ]; then ok "--quiet prints nothing"; else fail "--quiet printed: $(cat "$work/err.txt")"; fi
expect_success "triangulate lshape to vtk" triangulate "$examples/lshape.poly" -o "$work/lshape.vtk" --report "$work/lshape.json" --size 0.1
if [ "$(json_get "$work/lshape.json" "sorted(round(c['angle_degrees']) for c in r['input']['corners'])")" = "[90, 90, 90, 90, 90, 270]" ]; then
  ok "lshape corners: five of 90, one of 270"; else fail "lshape corners: $(json_get "$work/lshape.json" "r['input']['corners']")"; fi
if grep -q "DATASET UNSTRUCTURED_GRID" "$work/lshape.vtk"; then ok "vtk output"; else fail "vtk output"; fi

# --- field: disk (4 x +1/4), plate with 4 holes (16 x -1/4), sphere (8 x +1/4) --------------------
expect_success "field disk" field "$examples/disk.poly" -o "$work/disk.vtk" --report "$work/disk.json" --svg "$work/disk.svg" --size 0.05
if [ "$(json_get "$work/disk.json" "sorted(s['index'] for s in r['singularities'])")" = "[0.25, 0.25, 0.25, 0.25]" ] &&
   [ "$(json_get "$work/disk.json" "r['poincare_hopf']['holds']")" = "True" ]; then
  ok "disk: four singularities of +1/4, Poincare-Hopf holds"; else fail "disk singularities: $(json_get "$work/disk.json" "r.get('singularities')")"; fi
for key in cross_field singularities poincare_hopf timings_seconds peak_memory_bytes parameters input; do
  if json_get "$work/disk.json" "r['$key']" >/dev/null 2>&1; then ok "report has $key"; else fail "report lacks $key"; fi
done
expect_success "field plate4holes" field "$examples/plate4holes.poly" -o "$work/plate4.msh" --report "$work/plate4.json" --quiet
if [ "$(json_get "$work/plate4.json" "sum(1 for s in r['singularities'] if s['index'] == -0.25)")" = "16" ] &&
   [ "$(json_get "$work/plate4.json" "r['poincare_hopf']['expected']")" = "-4.0" ]; then
  ok "plate4holes: sixteen of -1/4"; else fail "plate4holes: $(json_get "$work/plate4.json" "[s['index'] for s in r['singularities']]")"; fi
# --- blocks on surfaces: the hemisphere decomposes into valid blocks
expect_success "blocks hemisphere (surface)" blocks "$data/bench/surfaces/hemisphere/small.off" -o "$work/hemi.vtk" --report "$work/hemi.json" --quiet
if [ -s "$work/hemi.vtk" ] && [ "$(json_get "$work/hemi.json" "r['blocks']['valid'] and r['blocks']['euler_relation_holds'] and r['blocks']['count'] == r['blocks']['four_sided'] > 0")" = "True" ] &&
   [ "$(json_get "$work/hemi.json" "'limit_cycles' in r['separatrices'] and r['input']['kind']")" = "surface" ]; then
  ok "blocks hemisphere: output written, report says valid"; else fail "blocks hemisphere: $(json_get "$work/hemi.json" "r.get('blocks')")"; fi
expect_success "blocks hemisphere to .msh" blocks "$data/bench/surfaces/hemisphere/small.off" -o "$work/hemi.msh" --quiet
if grep -q '\$Entities' "$work/hemi.msh"; then ok "blocks hemisphere: .msh written"; else fail "blocks hemisphere: no .msh"; fi
# --- sharp features: a cube (6 x 6 squares per face, each cut in two) meshes as its 6 faces: 8 valence-3 corners
python3 - "$work/cube.off" <<'PY'
import sys
n = 6; vid = {}; V = []; F = []
def v(g):
    if g not in vid: vid[g] = len(V); V.append(g)
    return vid[g]
for axis in range(3):
    for side in (0, n):
        for i in range(n):
            for j in range(n):
                def p(a, b):
                    c = [0, 0, 0]; c[axis] = side; c[(axis + 1) % 3] = a; c[(axis + 2) % 3] = b; return v(tuple(c))
                q = [p(i, j), p(i + 1, j), p(i + 1, j + 1), p(i, j + 1)]
                if side == 0: q.reverse()
                F += [(q[0], q[1], q[2]), (q[0], q[2], q[3])]
with open(sys.argv[1], "w") as f:
    f.write("OFF\n%d %d 0\n" % (len(V), len(F)))
    f.writelines("%g %g %g\n" % tuple(c / n for c in g) for g in V)
    f.writelines("3 %d %d %d\n" % t for t in F)
PY
"$cfqm" mesh "$work/cube.off" -o "$work/cube.msh" --report "$work/cube.json" --quiet
if [ "$(json_get "$work/cube.json" "(r['blocks']['count'], r['blocks']['valid'], r['quad_mesh']['irregular_interior_vertices'])")" = "(6, True, 8)" ]; then
  ok "mesh cube: its sharp edges bound 6 blocks, 8 irregular corners"; else fail "mesh cube: $(json_get "$work/cube.json" "(r.get('blocks', {}).get('count'), r.get('quad_mesh', {}).get('irregular_interior_vertices'), r.get('error'))")"; fi
# an invalid decomposition is an error unless --allow-invalid-blocks: the L-shape with its corners ignored
# (--feature-angle 100: no boundary vertex turns by more) is one block with no corner
expect_success "blocks lshape without corners, invalid allowed" blocks "$examples/lshape.poly" -o "$work/nocorner.vtk" --report "$work/nocorner.json" --feature-angle 100 --allow-invalid-blocks --quiet
if [ "$(json_get "$work/nocorner.json" "(r['blocks']['valid'], len(r['input']['corners']), r['blocks']['four_sided'])")" = "(False, 0, 0)" ] && [ -s "$work/nocorner.vtk" ]; then
  ok "blocks lshape without corners: written with --allow-invalid-blocks, report says invalid"
else fail "blocks lshape without corners: $(json_get "$work/nocorner.json" "r.get('blocks')")"; fi
expect_error "blocks on an invalid decomposition (lshape without corners)" "invalid block decomposition" "$work/nocorner2.vtk" blocks "$examples/lshape.poly" -o "$work/nocorner2.vtk" --feature-angle 100
# Triangle's face.poly (dangling segments, isolated points, corners between multiples of 90 degrees, a singularity
# merged with a convex corner): valid since separatrices end at a corner only along one of its own directions;
# the report lists every traced separatrix with its ends and whether the decomposition kept it
expect_success "blocks face.poly" blocks "$data/public/face.poly" -o "$work/facep.vtk" --report "$work/facep.json" --quiet
if [ "$(json_get "$work/facep.json" "r['blocks']['valid'] and r['blocks']['count'] == r['blocks']['four_sided'] and r['blocks']['euler_relation_holds'] and len(r['separatrices']['list']) == r['separatrices']['traced'] and sum(1 for s in r['separatrices']['list'] if s['kept']) == r['separatrices']['kept']")" = "True" ]; then
  ok "blocks face.poly: valid, four-sided blocks, Euler's relation; the separatrix list matches the counts"
else fail "blocks face.poly: $(json_get "$work/facep.json" "(r.get('blocks'), r.get('separatrices', {}).get('kept'))")"; fi
# the cylinder has no singularity and no separatrix: the cut rule's field lines make its annulus four-sided disks
expect_success "blocks cylinder (no singularity)" blocks "$data/bench/surfaces/cylinder/small.off" -o "$work/cyl.vtk" --report "$work/cyl.json" --quiet
if [ -s "$work/cyl.vtk" ] && [ "$(json_get "$work/cyl.json" "r['blocks']['valid'] and r['blocks']['euler_relation_holds'] and r['blocks']['count'] == r['blocks']['four_sided'] >= 2 and r['blocks']['non_disk_cuts'] >= 2 and len(r['singularities']) == 0")" = "True" ]; then
  ok "blocks cylinder: cut by field lines into four-sided blocks, report says valid"; else fail "blocks cylinder: $(json_get "$work/cyl.json" "r.get('blocks')")"; fi

expect_success "field sphere (surface)" field "$data/bench/surfaces/sphere/small.off" -o "$work/sphere.vtk" --report "$work/sphere.json" --quiet
if [ "$(json_get "$work/sphere.json" "r['input']['kind']")" = "surface" ] &&
   [ "$(json_get "$work/sphere.json" "sorted(s['index'] for s in r['singularities'])")" = "[0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25, 0.25]" ]; then
  ok "sphere: surface with eight of +1/4"; else fail "sphere: $(json_get "$work/sphere.json" "r.get('singularities')")"; fi

# --- blocks: disk (5 blocks, 8 separatrices after cleaning), L-shape (3), plate with 4 holes (all four-sided) ---
expect_success "blocks disk" blocks "$examples/disk.poly" -o "$work/bdisk.msh" --report "$work/bdisk.json" --svg "$work/bdisk.svg" --size 0.05 --quiet
if [ "$(json_get "$work/bdisk.json" "(r['blocks']['count'], r['blocks']['four_sided'], r['separatrices']['kept'], len(r['singularities']), r['blocks']['valid'])")" = "(5, 5, 8, 4, True)" ]; then
  ok "disk: 5 four-sided blocks, 8 separatrices, 4 singularities"; else fail "disk blocks: $(json_get "$work/bdisk.json" "(r.get('blocks'), r.get('separatrices'))")"; fi
expect_success "blocks lshape" blocks "$examples/lshape.poly" -o "$work/blshape.vtk" --report "$work/blshape.json" --size 0.1 --quiet
if [ "$(json_get "$work/blshape.json" "(r['blocks']['count'], r['blocks']['four_sided'])")" = "(3, 3)" ]; then
  ok "lshape: 3 four-sided blocks"; else fail "lshape blocks: $(json_get "$work/blshape.json" "r.get('blocks')")"; fi
if grep -q "separatrix" "$work/blshape.vtk" && grep -q "block" "$work/blshape.vtk"; then ok "blocks vtk has separatrices and block ids"; else fail "blocks vtk content"; fi
expect_success "blocks plate4holes" blocks "$examples/plate4holes.poly" -o "$work/bplate.msh" --report "$work/bplate.json" --quiet
if [ "$(json_get "$work/bplate.json" "r['blocks']['count'] == r['blocks']['four_sided'] and r['blocks']['valid'] and r['blocks']['euler_relation_holds']")" = "True" ]; then
  ok "plate4holes: every block four-sided, Euler's relation holds"; else fail "plate4holes blocks: $(json_get "$work/bplate.json" "r.get('blocks')")"; fi

# --- mesh: all quads, irregular vertices = singularities, quality at least the paper's Table 1 --------
for dom in disk lshape plate4holes; do
  expect_success "mesh $dom" mesh "$examples/$dom.poly" -o "$work/q_$dom.msh" --report "$work/q_$dom.json" --svg "$work/q_$dom.svg" --quiet
  if [ "$(json_get "$work/q_$dom.json" "r['quad_mesh']['irregular_interior_vertices'] == sum(1 for s in r['singularities'] if not s['on_boundary']) and r['quad_mesh']['irregular_boundary_vertices'] == 0 and r['quad_mesh']['quality']['min'] >= 0.47 and r['quad_mesh']['quality']['mean'] >= 0.93 and r['quad_mesh']['quality']['fraction_above_0_9'] >= 0.8 and r['quad_mesh']['quality']['mean'] >= r['quad_mesh']['quality_before_smoothing']['mean'] - 1e-12")" = "True" ]; then
    ok "$dom: irregular vertices are the singularities; quality above the paper's Table 1, better than TFI"
  else fail "$dom quad mesh: $(json_get "$work/q_$dom.json" "r.get('quad_mesh')")"; fi
  if [ -n "$shared" ] && [ -f "$shared/tools/quadcheck.py" ]; then
    python3 "$shared/tools/quadcheck.py" "$work/q_$dom.msh" --json "$work/qc_$dom.json" >/dev/null 2>&1
    if [ -f "$work/qc_$dom.json" ] &&
       [ "$(json_get "$work/qc_$dom.json" "(r['counts']['all_quad'], r['topology']['valence_identity']['holds'], r['topology']['orientation_consistent'], r['topology']['components'], r['validity']['inverted_faces'], r['validity']['nonconvex_quads'])")" = "(True, True, True, 1, 0, 0)" ] &&
       [ "$(json_get "$work/qc_$dom.json" "r['irregular']['interior_irregular']")" = "$(json_get "$work/q_$dom.json" "sum(1 for s in r['singularities'] if not s['on_boundary'])")" ]; then
      ok "quadcheck.py: $dom quad mesh is all-quad, valid, consistent; its irregular interior vertices are the singularities"
    else fail "quadcheck.py on the $dom quad mesh: $(head -c 300 "$work/qc_$dom.json")"; fi
  fi
done

# The issue-5 verdict on a planar quad mesh from quadcheck.py's JSON and cfqm's report: "ok" or "failed: <criteria>".
# Options: corners_and_tfi (boundary irregular vertices only at corners, Winslow not worse than TFI), disk_target
# (eta min >= 0.66, mean >= 0.98, fraction above 0.9 >= 97 %).
planar_quadcheck_verdict() {
  python3 - "$@" <<'QC'
import json, sys
qc, r, opts = json.load(open(sys.argv[1])), json.load(open(sys.argv[2])), set(sys.argv[3:])
c, t, v, d, e = qc["counts"], qc["topology"], qc["validity"], qc["domain"], qc["quality"]["eta"]
h = r["parameters"]["size"]
ns = sum(1 for s in r["singularities"] if not s["on_boundary"])
checks = {"all quads": c["all_quad"],
          "conforming": t["nonmanifold_edges"] == 0 and t["components"] == r["input"].get("connected_components", 1) and t["orientation_consistent"] and t["boundary_vertices_not_deg2"] == 0,
          "no inverted or degenerate quad": v["inverted_faces"] == 0 and v["bad_quads"] == 0 and c["degenerate_faces"] == 0,
          "boundary within h/10": d["boundary_hausdorff"] <= h / 10.,
          "area within 1e-3": abs(d["area_rel_diff"]) <= 1e-3,
          "interior irregular = singularities": qc["irregular"]["interior_irregular"] == ns,
          "eta min/mean/0.9": e["min"] >= 0.47 and e["mean"] >= 0.93 and e["frac_gt_0_9"] >= 0.8}
if "corners_and_tfi" in opts:
    checks["boundary irregular only at corners"] = qc["irregular"]["boundary_irregular"] <= len(r["input"]["corners"])
    checks["better than TFI"] = r["quad_mesh"]["quality"]["mean"] >= r["quad_mesh"]["quality_before_smoothing"]["mean"] - 1e-12
if "disk_target" in opts:
    checks["disk target"] = e["min"] >= 0.66 and e["mean"] >= 0.98 and e["frac_gt_0_9"] >= 0.97
bad = [k for k, ok in checks.items() if not ok]
print("ok" if not bad else "failed: " + ", ".join(bad) + " (area %.2e, boundary %.2e, h %.3g, eta %.3f/%.3f/%.3f)" %
      (d["area_rel_diff"], d["boundary_hausdorff"], h, e["min"], e["mean"], e["frac_gt_0_9"]))
QC
}

# --- mesh: a public input whose corners lie between multiples of 90 degrees (Triangle's double_hex3.poly: four
# singularities merged with 240-degree corners): valid blocks, irregular interior vertices = interior singularities,
# and judged by quadcheck.py against the triangulated domain: all quads, conforming, none inverted, boundary within
# h/10, area within 1e-3, interior irregular vertices = the interior singularities, boundary irregular vertices at
# most the corners, quality at least the paper's Table 1 (face.poly's blocks are valid, but its quad mesh is not yet
# there: an inverted quad; see scripts/sweep_planar.sh)
# --- mesh with boundary nodes: a square with a hole of 3 edges' radius, whose four -1/4 singularities lie within an
# edge and a half of the hole; with --boundary-node-distance 1.5 they become nodes on the hole (3 blocks each, like concave
# corners): valid blocks, no interior irregular vertex, and the four boundary irregular vertices are the nodes the
# report lists (boundary_node_singularities), judged by quadcheck.py against the triangulated domain
expect_success "mesh with boundary nodes" mesh "$data/handmade/square_small_hole.poly" --size 0.1 --boundary-node-distance 1.5 \
  -o "$work/q_bnodes.msh" --report "$work/q_bnodes.json" --quiet
if [ "$(json_get "$work/q_bnodes.json" "r['blocks']['valid'] and r['quad_mesh']['irregular_interior_vertices'] == 0 == sum(1 for s in r['singularities'] if not s['on_boundary']) and r['quad_mesh']['boundary_node_singularities'] == 4 == sum(1 for s in r['singularities'] if s['boundary_node'] and s['boundary_node_blocks'] == 3) and r['quad_mesh']['irregular_boundary_vertices'] == 4")" = "True" ]; then
  ok "square_small_hole.poly: 4 singularities made boundary nodes of 3 blocks, 4 irregular boundary vertices, none inside"
else fail "square_small_hole.poly with boundary nodes: $(json_get "$work/q_bnodes.json" "(r.get('blocks'), r.get('quad_mesh'), r.get('error'))" 2>&1 | head -c 400)"; fi
if [ -n "$shared" ] && [ -f "$shared/tools/quadcheck.py" ] && [ -f "$work/q_bnodes.msh" ]; then
  "$cfqm" triangulate "$data/handmade/square_small_hole.poly" --size 0.1 -o "$work/dom_bnodes.off" --quiet
  python3 "$shared/tools/quadcheck.py" "$work/q_bnodes.msh" --domain "$work/dom_bnodes.off" --json "$work/qc_bnodes.json" >/dev/null 2>&1
  verdict=$(planar_quadcheck_verdict "$work/qc_bnodes.json" "$work/q_bnodes.json")
  if [ "$verdict" = "ok" ] && [ "$(json_get "$work/qc_bnodes.json" "r['irregular']['boundary_irregular']")" = "4" ]; then
    ok "quadcheck.py: square_small_hole.poly with boundary nodes meets every criterion, 4 boundary irregular vertices"
  else fail "quadcheck.py on square_small_hole.poly with boundary nodes: $verdict, boundary irregular $(json_get "$work/qc_bnodes.json" "r['irregular']['boundary_irregular']")"; fi
fi
# --- mesh with a sharp tip: handmade/dart.poly's 28-degree tip. Kept (--cut-sharp-corners 0), the field puts its one
# +1/4 singularity on the tip vertex and trace_separatrices() makes it a tip node (an interior node of 3 blocks on the
# tip's bisector): valid blocks, the singularity interior and a tip node of the tip corner, and the quad mesh's one
# irregular interior vertex (valence 3) is it; without the rule the blocks are invalid (a 3-cornered block). No quad at
# a 28-degree tip reaches eta 28/90 = 0.31. By default `mesh` cuts the tip off 0.08 h from it (Sharp_corner_truncation):
# two 104-degree corners, no singularity, eta above the paper's floor, and quadcheck finds the boundary within h/10 of
# the uncut dart
expect_success "mesh dart.poly (sharp tip kept)" mesh "$data/handmade/dart.poly" --size 0.1 --cut-sharp-corners 0 -o "$work/q_dart.msh" --report "$work/q_dart.json" --quiet
if [ "$(json_get "$work/q_dart.json" "r['blocks']['valid'] and len(r['singularities']) == 1 and not r['singularities'][0]['on_boundary'] and r['input']['corners'][r['singularities'][0]['tip_node_corner']]['position'][:2] == [0.0, 0.0] and r['quad_mesh']['irregular_interior_vertices'] == 1 == r['quad_mesh']['interior_singularities'] and r['input']['cut_corners'] == [] and r['quad_mesh']['quality']['min'] < 28. / 90. + 1e-9")" = "True" ]; then
  ok "dart.poly, tip kept: the +1/4 singularity on the 28-degree tip is a tip node; valid blocks, one irregular interior vertex"
else fail "dart.poly, tip kept: $(json_get "$work/q_dart.json" "(r.get('singularities'), r.get('blocks'), r.get('quad_mesh'), r.get('error'))" 2>&1 | head -c 600)"; fi
expect_success "mesh dart.poly (sharp tip cut)" mesh "$data/handmade/dart.poly" --size 0.1 -o "$work/q_dartc.msh" --report "$work/q_dartc.json" --quiet
if [ "$(json_get "$work/q_dartc.json" "len(r['input']['cut_corners']) == 1 and r['input']['cut_corners'][0]['position'] == [0.0, 0.0] and r['blocks']['valid'] and r['quad_mesh']['interior_singularities'] == 0 == r['quad_mesh']['irregular_interior_vertices'] and r['quad_mesh']['quality']['min'] >= 0.47")" = "True" ]; then
  ok "dart.poly, tip cut: one corner cut, valid blocks, no singularity, eta min >= 0.47"
else fail "dart.poly, tip cut: $(json_get "$work/q_dartc.json" "(r['input'].get('cut_corners'), r.get('singularities'), r.get('quad_mesh', {}).get('quality'), r.get('error'))" 2>&1 | head -c 600)"; fi
if [ -n "$shared" ] && [ -f "$shared/tools/quadcheck.py" ] && [ -f "$work/q_dartc.msh" ]; then
  "$cfqm" triangulate "$data/handmade/dart.poly" -o "$work/dom_dart.off" --size 0.1 --quiet
  python3 "$shared/tools/quadcheck.py" "$work/q_dartc.msh" --domain "$work/dom_dart.off" --json "$work/qc_dartc.json" >/dev/null 2>&1
  verdict=$(planar_quadcheck_verdict "$work/qc_dartc.json" "$work/q_dartc.json" corners_and_tfi)
  if [ "$verdict" = "ok" ]; then ok "quadcheck.py: dart.poly with its tip cut meets every criterion against the uncut dart"
  else fail "quadcheck.py on dart.poly with its tip cut: $verdict"; fi
fi
expect_error "bad --cut-sharp-corners" "cut-sharp-corners must be in" "$work/x.msh" mesh "$data/handmade/dart.poly" --cut-sharp-corners -5 -o "$work/x.msh" --quiet
expect_error "negative --boundary-node-distance" "boundary-node-distance must be a finite number >= 0" "$work/x.msh" mesh "$data/handmade/square_small_hole.poly" --boundary-node-distance -1 -o "$work/x.msh" --quiet

for pub in double_hex3; do
  expect_success "mesh public $pub.poly" mesh "$data/public/$pub.poly" -o "$work/q_$pub.msh" --report "$work/q_$pub.json" --quiet
  if [ "$(json_get "$work/q_$pub.json" "r['blocks']['valid'] and r['quad_mesh']['irregular_interior_vertices'] == sum(1 for s in r['singularities'] if not s['on_boundary'])")" = "True" ]; then
    ok "$pub.poly: valid blocks; irregular interior vertices are the singularities"
  else fail "$pub.poly: $(json_get "$work/q_$pub.json" "(r.get('blocks'), r.get('quad_mesh'), r.get('error'))" 2>&1 | head -c 400)"; fi
  if [ -n "$shared" ] && [ -f "$shared/tools/quadcheck.py" ] && [ -f "$work/q_$pub.msh" ]; then
    "$cfqm" triangulate "$data/public/$pub.poly" -o "$work/dom_$pub.off" --quiet
    python3 "$shared/tools/quadcheck.py" "$work/q_$pub.msh" --domain "$work/dom_$pub.off" --json "$work/qc_$pub.json" >/dev/null 2>&1
    verdict=$(planar_quadcheck_verdict "$work/qc_$pub.json" "$work/q_$pub.json" corners_and_tfi)
    if [ "$verdict" = "ok" ]; then ok "quadcheck.py: $pub.poly quad mesh meets every criterion"; else fail "quadcheck.py on $pub.poly: $verdict"; fi
  fi
done
# --- mesh on a planar domain of two connected components (two squares touching at a corner, like the body and the
# tail of CGAL's fish.poly): each component is meshed on its own into one output mesh with two components, the two
# 10 x 10 grids; the stages that compute one field still ask for one component
expect_success "mesh two touching squares (2 components)" mesh "$data/handmade/two_squares_touching.poly" -o "$work/two_sq.msh" --report "$work/two_sq.json" --size 0.1 --quiet
if [ "$(json_get "$work/two_sq.json" "(r['input']['connected_components'], r['blocks']['count'], r['blocks']['valid'], r['quad_mesh']['quads'], r['quad_mesh']['quality']['min'] > 0.999)")" = "(2, 2, True, 200, True)" ]; then
  ok "mesh two touching squares: two components, two blocks, 200 square quads"
else fail "mesh two touching squares: $(json_get "$work/two_sq.json" "(r.get('input'), r.get('blocks'), r.get('quad_mesh'), r.get('error'))" 2>&1 | head -c 400)"; fi
if [ -n "$shared" ] && [ -f "$shared/tools/quadcheck.py" ] && [ -f "$work/two_sq.msh" ]; then
  python3 "$shared/tools/quadcheck.py" "$work/two_sq.msh" --json "$work/qc_two_sq.json" >/dev/null 2>&1
  if [ "$(json_get "$work/qc_two_sq.json" "(r['counts']['all_quad'], r['topology']['components'], r['topology']['nonmanifold_edges'], r['validity']['inverted_faces'], abs(r['area'] - 2.) < 1e-9)")" = "(True, 2, 0, 0, True)" ]; then
    ok "quadcheck.py: two touching squares give two conforming all-quad components of area 2"
  else fail "quadcheck.py on two touching squares: $(head -c 300 "$work/qc_two_sq.json")"; fi
fi
# triangulate accepts several components (the sweep's quadcheck reference domain for a .poly): the OFF output keeps
# both squares, two edge-connected components of area 1 each, and the quad mesh above is judged against it
expect_success "triangulate two touching squares (2 components)" triangulate "$data/handmade/two_squares_touching.poly" -o "$work/dom_two_sq.off" --report "$work/dom_two_sq.json" --size 0.1 --quiet
if [ "$(python3 - "$work/dom_two_sq.off" <<'PY'
import sys
tok = open(sys.argv[1]).read().split()
assert tok[0] == "OFF"
nv, nf = int(tok[1]), int(tok[2])
xy = [(float(tok[4 + 3 * i]), float(tok[5 + 3 * i])) for i in range(nv)]
k = 4 + 3 * nv
faces = []
for _ in range(nf):
    n = int(tok[k]); faces.append([int(t) for t in tok[k + 1:k + 1 + n]]); k += n + 1
parent = list(range(nf))
def find(i):
    while parent[i] != i: parent[i] = parent[parent[i]]; i = parent[i]
    return i
by_edge = {}
for f, vs in enumerate(faces):
    for a, b in zip(vs, vs[1:] + vs[:1]):
        g = by_edge.setdefault((min(a, b), max(a, b)), f)
        parent[find(f)] = find(g)
area = {}
for f, vs in enumerate(faces):
    (ax, ay), (bx, by), (cx, cy) = (xy[v] for v in vs)
    r = find(f); area[r] = area.get(r, 0.) + ((bx - ax) * (cy - ay) - (cx - ax) * (by - ay)) / 2
print(all(len(vs) == 3 for vs in faces), nf > 0, sorted(round(a, 9) for a in area.values()))
PY
)" = "True True [1.0, 1.0]" ] && [ "$(json_get "$work/dom_two_sq.json" "r['input']['connected_components']")" = "2" ]; then
  ok "triangulate two touching squares: triangles, two components of area 1"
else fail "triangulate two touching squares: $(head -c 300 "$work/dom_two_sq.json")"; fi
if [ -n "$shared" ] && [ -f "$shared/tools/quadcheck.py" ] && [ -f "$work/two_sq.msh" ] && [ -f "$work/dom_two_sq.off" ]; then
  python3 "$shared/tools/quadcheck.py" "$work/two_sq.msh" --domain "$work/dom_two_sq.off" --json "$work/qc_two_sq_dom.json" >/dev/null 2>&1
  verdict=$(planar_quadcheck_verdict "$work/qc_two_sq_dom.json" "$work/two_sq.json" corners_and_tfi)
  if [ "$verdict" = "ok" ]; then ok "quadcheck.py: two touching squares judged against their triangulation"; else fail "quadcheck.py on two touching squares against their triangulation: $verdict"; fi
fi
expect_error "field on two components" "2 connected components" "$work/two_sq.vtk" field "$data/handmade/two_squares_touching.poly" -o "$work/two_sq.vtk"
# --- mesh on the bench planar domains with curved boundaries (Gmsh triangulations, boundary edges about the quad
# size): enough boundary nodes on the holes and the ellipse for area within 1e-3 and boundary within h/10, at cfqm's
# default size and at 0.05, judged by quadcheck.py against the input mesh; the disk at the default size reaches the
# target of issue 5 (eta min near 2/3, mean >= 0.98, fraction above 0.9 >= 97 %)
if [ -n "$shared" ] && [ -f "$shared/tools/quadcheck.py" ] && [ -d "$shared/data/bench/planar" ]; then
  for run in "plate4holes -" "plate7holes -" "plate7holes 0.05" "ellipse_e095 0.05" "ellipse_e095 -" "disk -"; do
    read -r dom size_arg <<< "$run"; sz=(); [ "$size_arg" != "-" ] && sz=(--size "$size_arg")
    tag="bench_${dom}_$size_arg"; in="$shared/data/bench/planar/$dom/small.msh"
    expect_success "mesh bench $dom $size_arg" mesh "$in" -o "$work/$tag.msh" --report "$work/$tag.json" "${sz[@]}" --quiet
    python3 "$shared/tools/quadcheck.py" "$work/$tag.msh" --domain "$in" --json "$work/qc_$tag.json" >/dev/null 2>&1
    extra=(); [ "$dom" = disk ] && extra=(disk_target)
    verdict=$(planar_quadcheck_verdict "$work/qc_$tag.json" "$work/$tag.json" "${extra[@]}")
    if [ "$verdict" = "ok" ]; then ok "quadcheck.py: bench $dom (size $size_arg) meets every criterion (area, boundary, quality)"
    else fail "quadcheck.py on bench $dom (size $size_arg): $verdict"; fi
  done
else
  echo "skip - bench planar domains judged by quadcheck.py (no team data folder)"
fi

# --- mesh on a public MFEM triangle mesh (square with a 24-gon hole, MFEM's square-disc.mesh read by IO/fem_meshes.h):
# judged by quadcheck.py against the same mesh converted to OFF by `cfqm triangulate` (no --size: the input unchanged)
if [ -n "$shared" ] && [ -f "$shared/tools/quadcheck.py" ] && [ -f "$shared/data/public/planar/mfem/square-disc.mesh" ]; then
  in="$shared/data/public/planar/mfem/square-disc.mesh"
  expect_success "mesh MFEM square-disc.mesh" mesh "$in" -o "$work/sqd.msh" --report "$work/sqd.json" --quiet
  expect_success "triangulate MFEM square-disc.mesh to OFF" triangulate "$in" -o "$work/sqd_domain.off" --quiet
  python3 "$shared/tools/quadcheck.py" "$work/sqd.msh" --domain "$work/sqd_domain.off" --json "$work/qc_sqd.json" >/dev/null 2>&1
  verdict=$(planar_quadcheck_verdict "$work/qc_sqd.json" "$work/sqd.json" corners_and_tfi)
  if [ "$verdict" = "ok" ]; then ok "quadcheck.py: square-disc.mesh (MFEM) quad mesh meets every criterion"
  else fail "quadcheck.py on square-disc.mesh: $verdict"; fi
else
  echo "skip - MFEM square-disc.mesh judged by quadcheck.py (no team data folder)"
fi

# --- public planar inputs of the team folder that may not be copied, judged by quadcheck.py against every criterion
# of issue 5, quality floor included: all quads, one component, none inverted, boundary within h/10, area within
# 1e-3, interior irregular vertices = the singularities, boundary ones at most the corners, eta floor; and valid
# blocks. DOMAIN is what quadcheck compares with: "input" (a triangle mesh) or "triangulation" (a .poly: its
# triangulation at the size the mesh used).
judge_team_planar() { # TAG INPUT DOMAIN
  local tag=$1 in=$2 domain=$3 dom=$2 verdict
  expect_success "mesh $(basename "$in")" mesh "$in" -o "$work/q_$tag.msh" --report "$work/q_$tag.json" --quiet
  if [ "$domain" = triangulation ]; then
    dom="$work/dom_$tag.off"
    "$cfqm" triangulate "$in" -o "$dom" --size "$(json_get "$work/q_$tag.json" "r['parameters']['size']")" --quiet
  fi
  python3 "$shared/tools/quadcheck.py" "$work/q_$tag.msh" --domain "$dom" --json "$work/qc_$tag.json" >/dev/null 2>&1
  verdict=$( [ -f "$work/qc_$tag.json" ] && planar_quadcheck_verdict "$work/qc_$tag.json" "$work/q_$tag.json" corners_and_tfi)
  if [ "$(json_get "$work/q_$tag.json" "r['blocks']['valid']")" = "True" ] && [ "$verdict" = "ok" ]; then
    ok "$(basename "$in"): valid blocks; quadcheck.py: every criterion of issue 5, quality floor included"
  else fail "$(basename "$in"): ${verdict:-no quadcheck report} $(json_get "$work/q_$tag.json" "(r.get('blocks', {}).get('valid'), r.get('error'))" 2>&1 | head -c 300)"; fi
}
# woody.obj (gingerbread man, no licence to copy it): its crotch has a 270- and a 214-degree corner one edge apart (one
# block corner), its hands +1/4 singularities beside flat corners (anchored, not merged), its head a connection whose
# kept copy arrives far off (blended); eta 0.35 / 0.92 / 75 % while the global corner-angle smoother's steps were
# rejected whole because one boundary edge overdrew the sliver budget or sat at its deviation limit, 0.66 / 0.95 / 88 %
# since. Triangle's A.poly (its own terms restrict redistribution): eta 0.63 / 0.932 / 76 % while no step of that
# smoother was accepted (one boundary edge at its deviation limit exceeded it by round-off at any step), 0.63 / 0.97 /
# 92 % since.
for pub in "woody common-3d-test-models/woody.obj input" "A triangle/A.poly triangulation"; do
  read -r tag rel domain <<< "$pub"
  if [ -n "$shared" ] && [ -f "$shared/tools/quadcheck.py" ] && [ -f "$shared/data/public/planar/$rel" ]; then
    judge_team_planar "$tag" "$shared/data/public/planar/$rel" "$domain"
  else
    echo "skip - $(basename "$rel") judged by quadcheck.py (no team data folder)"
  fi
done

# --- mesh on surfaces: a chart per block; all quads, irregular vertices = singularities, judged by quadcheck.py
# (the cylinder has no singularity: its blocks come from the cut rule's field lines)
for surf in hemisphere sphere cylinder; do
  expect_success "mesh $surf (surface)" mesh "$data/bench/surfaces/$surf/small.off" -o "$work/q_$surf.msh" --report "$work/q_$surf.json" --quiet
  if [ "$(json_get "$work/q_$surf.json" "r['input']['kind'] == 'surface' and r['quad_mesh']['quads'] > 0 and r['quad_mesh']['irregular_interior_vertices'] == r['quad_mesh']['interior_singularities'] == sum(1 for s in r['singularities'] if not s['on_boundary']) and r['quad_mesh']['quality']['min'] >= 0.3 and r['quad_mesh']['quality']['mean'] >= 0.9")" = "True" ]; then
    ok "$surf: irregular vertices are the singularities, eta_min >= 0.3, eta_mean >= 0.9"
  else fail "$surf quad mesh: $(json_get "$work/q_$surf.json" "r.get('quad_mesh')")"; fi
  if [ -n "$shared" ] && [ -f "$shared/tools/quadcheck.py" ]; then
    python3 "$shared/tools/quadcheck.py" "$work/q_$surf.msh" --domain "$data/bench/surfaces/$surf/small.off" --json "$work/qc_$surf.json" >/dev/null 2>&1
    if [ -f "$work/qc_$surf.json" ] &&
       [ "$(json_get "$work/qc_$surf.json" "(r['counts']['all_quad'], r['topology']['valence_identity']['holds'], r['topology']['orientation_consistent'], r['topology']['components'], r['validity']['bad_quads'], r['validity']['normal_flips'], r['topology']['euler_characteristic'], r['domain']['surface_dist_mesh_vertices_to_ref_max_rel'] * r['domain']['reference_bbox_diagonal'] <= $(json_get "$work/q_$surf.json" "r['parameters']['size']") / 10)")" = "$(json_get "$work/q_$surf.json" "(True, True, True, 1, 0, 0, r['input']['euler_characteristic'], True)")" ] &&
       [ "$(json_get "$work/qc_$surf.json" "r['irregular']['interior_irregular']")" = "$(json_get "$work/q_$surf.json" "r['quad_mesh']['interior_singularities']")" ]; then
      ok "quadcheck.py: $surf quad mesh is all-quad, valid, consistent, no normal flip, chi of the input, nodes within h/10 of it; irregular vertices = singularities"
    else fail "quadcheck.py on the $surf quad mesh: $(head -c 400 "$work/qc_$surf.json")"; fi
  fi
done

# --- eight.off (genus 2): a valid decomposition whose T-junctions (cut limit cycles) force chords to 0 segments
# (issue 6): `blocks` reports the forced curves, `mesh` without the rescue turn scan fails naming the chord, its
# relations and T-junctions (with it, below, it meshes another turn of the field)
expect_success "blocks eight.off" blocks "$data/public/eight.off" -o "$work/b_eight.vtk" --report "$work/b_eight.json" --quiet
if [ "$(json_get "$work/b_eight.json" "r['blocks']['valid'] and r['blocks']['chords']['curves_forced_to_zero'] > 0 and r['blocks']['chords']['t_junction_relations'] > 0")" = "True" ]; then
  ok "blocks eight.off: valid, the report counts the curves its T-junctions force to 0"; else fail "blocks eight.off: $(json_get "$work/b_eight.json" "r.get('blocks')")"; fi
expect_error "mesh eight.off: the error names the forced chord and its T-junctions" \
  "chord K[0-9]+ .*forces it to 0 segments.*T-junction at node [0-9]+: end of separatrix [0-9]+" "$work/q_eight.msh" \
  mesh "$data/public/eight.off" -o "$work/q_eight.msh" --turn-scan-rescue 0 --quiet

# --- fandisk.off (team folder only: no licence to ship it): a crease fading out left a spur of 4 sharp edges folded
# back 21.6 degrees onto it; as feature curves they made a three-cornered wedge, and the repair's removal of the
# spur's continuation slit a block (and a five-cornered block beside it). The spur is dropped: all blocks valid.
fandisk="$shared/data/public/surfaces/libigl-tutorial-data/fandisk.off"
if [ -n "$shared" ] && [ -f "$fandisk" ]; then
  expect_success "blocks fandisk.off" blocks "$fandisk" -o "$work/b_fandisk.vtk" --report "$work/b_fandisk.json" --quiet
  if [ "$(json_get "$work/b_fandisk.json" "r['blocks']['valid'] and r['blocks']['four_sided'] == r['blocks']['count'] > 0 and r['poincare_hopf']['holds']")" = "True" ]; then
    ok "blocks fandisk.off: every block a four-sided disk"; else fail "blocks fandisk.off: $(json_get "$work/b_fandisk.json" "r.get('blocks')")"; fi
  # separatrices from the 270-degree corners of its stepped face ended 0.3 edges from the next corner: T-junctions
  # whose curve to the corner no mesh can hold (chords forced to 0, `mesh` failed). They end at the corner now.
  if [ "$(json_get "$work/b_fandisk.json" "r['blocks']['chords']['curves_forced_to_zero']")" = "0" ]; then
    ok "blocks fandisk.off: no curve forced to 0 segments"; else fail "blocks fandisk.off: $(json_get "$work/b_fandisk.json" "r['blocks']['chords']")"; fi
  expect_success "mesh fandisk.off" mesh "$fandisk" -o "$work/q_fandisk.msh" --report "$work/q_fandisk.json" --quiet
  if [ -f "$shared/tools/quadcheck.py" ] && [ -f "$work/q_fandisk.msh" ]; then
    python3 "$shared/tools/quadcheck.py" "$work/q_fandisk.msh" --domain "$fandisk" --json "$work/qc_fandisk.json" >/dev/null 2>&1
    if [ -f "$work/qc_fandisk.json" ] &&
       [ "$(json_get "$work/qc_fandisk.json" "(r['counts']['all_quad'], r['topology']['orientation_consistent'], r['topology']['components'], r['topology']['euler_characteristic'], r['domain']['surface_dist_mesh_vertices_to_ref_max_rel'] * r['domain']['reference_bbox_diagonal'] <= $(json_get "$work/q_fandisk.json" "r['parameters']['size']") / 10)")" = "(True, True, 1, 2, True)" ]; then
      ok "quadcheck.py: fandisk quad mesh all-quad, consistently oriented, one component, chi 2, nodes within h/10 of the input"
    else fail "quadcheck.py on the fandisk quad mesh: $(head -c 400 "$work/qc_fandisk.json")"; fi
    # a separatrix from a 270-degree corner of the stepped face passed the next 270-degree corner 0.02 edges away and
    # ran on beside its crease: a block side folding back on itself (2 folded quads, eta 0) and two corners of the
    # wrong valence. It ends at that corner now.
    if [ "$(json_get "$work/qc_fandisk.json" "(r['validity']['bad_faces'], r['quality']['eta']['min'] > 0.)")" = "(0, True)" ]; then
      ok "quadcheck.py: no folded fandisk quad (eta min $(json_get "$work/qc_fandisk.json" "round(r['quality']['eta']['min'], 3)"))"
    else fail "quadcheck.py: fandisk quads folded: $(json_get "$work/qc_fandisk.json" "(r['validity'], r['quality']['eta'])")"; fi
    # interior irregular vertices exactly the singularities: as many of valence 3 as of index +1/4, of 5 as of -1/4
    want=$(json_get "$work/q_fandisk.json" "sorted({'3': sum(1 for s in r['singularities'] if s['index'] > 0 and not s['cancelled']), '5': sum(1 for s in r['singularities'] if s['index'] < 0 and not s['cancelled'])}.items())")
    got=$(json_get "$work/qc_fandisk.json" "sorted(r['irregular']['interior_valence_hist'].items())")
    if [ "$want" = "$got" ]; then ok "quadcheck.py: fandisk's irregular vertices are its singularities ($got)"
    else fail "quadcheck.py: fandisk irregular vertices $got, singularities $want"; fi
  fi
  # every edge of the input with a dihedral angle above the sharp-edge angle lies within h/10 of the quad edges (10
  # samples per edge), except the 4 of the folded spur the feature detection drops (sharp_features.h: dihedral 61-76
  # degrees, but they leave the crease 21.6 degrees from it, a sector no block corner holds)
  if [ -f "$shared/tools/quadcheck.py" ] && [ -f "$work/q_fandisk.msh" ]; then
    far=$(python3 - "$shared/tools" "$fandisk" "$work/q_fandisk.msh" "$work/q_fandisk.json" <<'PY'
import json, math, sys
sys.path.insert(0, sys.argv[1])
import quadcheck as qc
R, M, rep = qc.read_mesh(sys.argv[2]), qc.read_mesh(sys.argv[3]), json.load(open(sys.argv[4]))
h, angle = rep['parameters']['size'], rep['parameters']['sharp_edge_angle_degrees']
P = R.points
def normal(f):
    a, b, c = P[f[0]], P[f[1]], P[f[2]]
    u = [b[k] - a[k] for k in range(3)]; v = [c[k] - a[k] for k in range(3)]
    n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]]
    l = math.sqrt(sum(x * x for x in n)); return [x / l for x in n]
N = [normal(f) for f in R.faces]
faces_of = {}
for i, f in enumerate(R.faces):
    for k in range(3): faces_of.setdefault(tuple(sorted((f[k], f[(k + 1) % 3]))), []).append(i)
cos_sharp = math.cos(math.radians(angle))
feature = [e for e, fs in faces_of.items() if len(fs) == 2 and sum(N[fs[0]][k] * N[fs[1]][k] for k in range(3)) < cos_sharp]
edges = set()
for f in M.faces:
    for k in range(len(f)): edges.add(tuple(sorted((f[k], f[(k + 1) % len(f)]))))
segs, boxes = qc._segments(M.points, list(edges))
lo, hi = qc._union_box(*(boxes + [qc.bbox(P)]))
grid = qc.Grid(segs, boxes, [x - 1. for x in lo], [x + 1. for x in hi], "seg")
far = sum(1 for e in feature if max(math.sqrt(grid.nearest_d2(*p)) for p in qc._samples(P, [e], 10)) > h / 10.)
print(len(feature), far)
PY
)
    if [ "${far#* }" -le 4 ] 2>/dev/null; then ok "fandisk: ${far#* } of ${far% *} feature edges beyond h/10 of the quad edges (the dropped spur's 4 at most)"
    else fail "fandisk: feature edges (count, beyond h/10 of the quad edges): $far"; fi
  fi
fi

# --- a planar mesh in an oblique plane is processed as planar and written back in its plane ---------
python3 - "$data/bench/planar/disk/small.msh" "$work/oblique.off" <<'EOF'
import math, sys
# read the Gmsh 4.1 disk (nodes and triangles), rotate it about the x axis by 40 degrees, shift it
lines = open(sys.argv[1]).read().split("\n")
i = lines.index("$Nodes"); nb, nn = map(int, lines[i + 1].split()[:2]); i += 2
nodes = {}
for _ in range(nb):
    dim, tag, param, n = map(int, lines[i].split()); i += 1
    tags = [int(lines[i + k]) for k in range(n)]; i += n
    for k in range(n):
        nodes[tags[k]] = tuple(map(float, lines[i + k].split())); 
    i += n
i = lines.index("$Elements"); nb = int(lines[i + 1].split()[0]); i += 2
tris = []
for _ in range(nb):
    dim, tag, typ, n = map(int, lines[i].split()); i += 1
    for k in range(n):
        if typ == 2: tris.append(list(map(int, lines[i + k].split()))[1:])
    i += n
ids = sorted(nodes); index = {t: j for j, t in enumerate(ids)}
c, s = math.cos(0.7), math.sin(0.7)
with open(sys.argv[2], "w") as f:
    f.write("OFF\n%d %d 0\n" % (len(ids), len(tris)))
    for t in ids:
        x, y, z = nodes[t]
        f.write("%.17g %.17g %.17g\n" % (x + 3, c * y - s * z + 1, s * y + c * z - 2))
    for a, b, d in tris:
        f.write("3 %d %d %d\n" % (index[a], index[b], index[d]))
EOF
expect_success "field on an oblique planar mesh" field "$work/oblique.off" -o "$work/oblique_out.off" --report "$work/oblique.json" --quiet
if [ "$(json_get "$work/oblique.json" "r['input']['kind']")" = "planar" ] &&
   [ "$(json_get "$work/oblique.json" "len(r['singularities'])")" = "4" ] &&
   python3 - "$work/oblique.off" "$work/oblique_out.off" <<'EOF'
import sys
def pts(f):
    t = open(f).read().split(); nv = int(t[1]); return [tuple(map(float, t[4 + 3 * k: 7 + 3 * k])) for k in range(nv)]
a, b = pts(sys.argv[1]), pts(sys.argv[2])
assert len(a) == len(b)
assert max(max(abs(p - q) for p, q in zip(u, v)) for u, v in zip(a, b)) < 1e-9
EOF
then ok "oblique plane: planar, 4 singularities, written back in its plane"; else fail "oblique plane: $(head -c 300 "$work/oblique.json")"; fi

# --- determinism -------------------------------------------------------------------------------------
"$cfqm" field "$examples/plate4holes.poly" -o "$work/plate4_again.msh" --quiet
if cmp -s "$work/plate4.msh" "$work/plate4_again.msh"; then ok "same input, same output bit for bit"; else fail "output differs between two runs"; fi

# --- independent checker (team data folder only) ------------------------------------------------------
if [ -n "$shared" ] && [ -f "$shared/tools/quadcheck.py" ]; then
  python3 "$shared/tools/quadcheck.py" "$work/plate.msh" --json "$work/qc.json" >/dev/null 2>&1
  if [ -f "$work/qc.json" ] &&
     [ "$(json_get "$work/qc.json" "(r['topology']['euler_characteristic'], r['topology']['boundary_loops'], r['topology']['components'], r['topology']['orientation_consistent'], r['topology']['nonmanifold_edges'], r['validity']['inverted_faces'], r['counts']['degenerate_faces'], r['counts']['unused_vertices'])")" = "(-3, 5, 1, True, 0, 0, 0, 0)" ]; then
    ok "quadcheck.py: triangulation of plate4holes is valid (chi -3, 5 loops, consistent, no inverted face)"
  else fail "quadcheck.py on plate4holes: $(head -c 400 "$work/qc.json")"; fi
else
  echo "skip - quadcheck.py (no team data folder)"
fi

# --- mesh with the turn scan (closed feature-free surface): the chosen turn's blocks are meshed, no more than unturned
expect_success "mesh sphere --turn-scan 6" mesh "$data/bench/surfaces/sphere/small.off" -o "$work/q_sphere_ts.msh" --report "$work/q_sphere_ts.json" --turn-scan 6 --quiet
if [ "$(json_get "$work/q_sphere_ts.json" "r['turn_scan']['applicable'] and r['turn_scan']['turns'] == 6 and len(r['turn_scan']['entries']) == 6 and r['blocks']['count'] == r['turn_scan']['entries'][r['turn_scan']['chosen_k']]['blocks'] <= r['turn_scan']['entries'][0]['blocks'] and r['blocks']['valid'] and r['quad_mesh']['irregular_interior_vertices'] == r['quad_mesh']['interior_singularities'] and 'turn_scan' in r['timings_seconds']")" = "True" ]; then
  ok "mesh sphere --turn-scan 6: report section turn_scan, the chosen turn's blocks meshed, no more than turn 0's"
else fail "mesh sphere --turn-scan 6: $(json_get "$work/q_sphere_ts.json" "r.get('turn_scan', r.get('error'))" | head -c 400)"; fi

# --- the rescue turn scan (default --turn-scan-rescue 6): eight.off, which cannot be meshed unturned (above), meshes
expect_success "mesh eight.off (rescue turn scan)" mesh "$data/public/eight.off" -o "$work/q_eight.msh" --report "$work/q_eight.json" --quiet
if [ "$(json_get "$work/q_eight.json" "r['turn_scan']['rescue'] and r['turn_scan']['chosen_k'] != 0 and r['blocks']['valid'] and r['quad_mesh']['irregular_interior_vertices'] == r['quad_mesh']['interior_singularities']")" = "True" ]; then
  ok "eight.off: the solved field cannot be meshed, the rescue scan meshes another turn"
else fail "eight.off rescue: $(json_get "$work/q_eight.json" "r.get('turn_scan', r.get('error'))" | head -c 400)"; fi

echo "$passed passed, $failed failed"
[ $failed -eq 0 ]
