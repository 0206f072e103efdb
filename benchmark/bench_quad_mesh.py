#!/usr/bin/env python3
"""Quad-mesh benchmark: our pipeline (bench_quad_mesh) against Gmsh on the paper's planar domains.

usage: bench_quad_mesh.py BENCH_BINARY [--quick] [--only DOMAIN,DOMAIN...]

For every domain and size h:
  * ours: `bench_quad_mesh DOMAIN h --tri-size T --msh F` (cross field on a triangulation of size T,
    quads of size h), its own numbers, and quadcheck.py on the written .msh;
  * Gmsh (the `gmsh` module of /usr/bin/python3, geometry rebuilt with its OpenCASCADE API, mesh size h):
    Mesh.Algorithm 9 (packing of parallelograms) + RecombineAll, and Mesh.Algorithm 6 +
    RecombinationAlgorithm 3 (blossom full-quad) + RecombineAll. Each Gmsh run is a subprocess (a crash
    is reported, not fatal); quads, eta and irregular interior vertices come from quadcheck.py on its .msh.
eta = max(1 - 2/pi max|pi/2 - alpha_i|, 0) (paper eq. 19), as computed by quadcheck.py for every mesher.
"""
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED = os.environ.get("CFQM_SHARED_DIR", os.path.join(HERE, "..", "..", "shared"))
QUADCHECK = os.path.join(SHARED, "tools", "quadcheck.py")
PY = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable

# name -> (rectangle or disk, holes); triangulation size T for the cross field; two quad sizes
DOMAINS = {
    "disk": (("disk", 0, 0, 1, 1), [], 0.08, (0.05, 0.025)),
    "ellipse_e071": (("disk", 0, 0, 1, (1 - 0.71 ** 2) ** 0.5), [], 0.08, (0.05, 0.025)),
    "ellipse_e095": (("disk", 0, 0, 1, (1 - 0.95 ** 2) ** 0.5), [], 0.048, (0.03, 0.015)),
    "plate4holes": (("rect", 0, 0, 4, 2), [(0.80, 0.70, .30), (1.90, 1.25, .40), (2.95, 0.60, .25), (3.30, 1.40, .30)],
                    0.1, (0.05, 0.025)),
    "plate7holes": (("rect", 0, 0, 6, 3), [(0.80, 0.80, .35), (0.90, 2.15, .30), (2.10, 1.40, .45), (3.30, 0.65, .30),
                                           (3.40, 2.30, .35), (4.60, 1.50, .40), (5.40, 0.55, .25)], 0.1, (0.05, 0.025)),
    "lshape": (("poly", [(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]), [], 0.1, (0.05, 0.025)),
    # the other bench domains, as bench_quad_mesh builds them (the square with a hole at half the scale of the bench's
    # [-1,1]^2 with r = 0.4, hence half its sizes)
    "square": (("rect", 0, 0, 1, 1), [], 0.08, (0.05, 0.025)),
    "square_hole": (("rect", 0, 0, 1, 1), [(0.5, 0.5, 0.2)], 0.04, (0.025, 0.0125)),
}

GMSH_JOB = r'''
import gmsh, json, sys, time
spec = json.loads(sys.argv[1])
gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
occ = gmsh.model.occ
o = spec["outer"]
if o[0] == "disk":
    s = occ.addDisk(o[1], o[2], 0, o[3], o[4])
elif o[0] == "poly":
    pts = [occ.addPoint(x, y, 0) for (x, y) in o[1]]
    lines = [occ.addLine(pts[i], pts[(i + 1) % len(pts)]) for i in range(len(pts))]
    s = occ.addPlaneSurface([occ.addCurveLoop(lines)])
else:
    s = occ.addRectangle(o[1], o[2], 0, o[3] - o[1], o[4] - o[2])
holes = [occ.addDisk(x, y, 0, r, r) for (x, y, r) in spec["holes"]]
if holes:
    occ.cut([(2, s)], [(2, t) for t in holes])
occ.synchronize()
h = spec["h"]
gmsh.option.setNumber("Mesh.MeshSizeMin", h)
gmsh.option.setNumber("Mesh.MeshSizeMax", h)
gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
gmsh.option.setNumber("Mesh.Algorithm", spec["algorithm"])
gmsh.option.setNumber("Mesh.RecombineAll", 1)
if spec.get("recombination") is not None:
    gmsh.option.setNumber("Mesh.RecombinationAlgorithm", spec["recombination"])
t = time.time()
c = time.process_time()
gmsh.model.mesh.generate(2)
cpu = time.process_time() - c
elapsed = time.time() - t
gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
gmsh.write(spec["out"])
gmsh.finalize()
print(json.dumps({"time": elapsed, "cpu": cpu}))
'''


def quadcheck(msh):
    js = msh + ".json"
    r = subprocess.run([PY, QUADCHECK, msh, "--json", js], capture_output=True, text=True)
    if not os.path.exists(js):
        return None
    with open(js) as f:
        j = json.load(f)

    def find(o, k):
        if isinstance(o, dict):
            if k in o:
                return o[k]
            for v in o.values():
                x = find(v, k)
                if x is not None:
                    return x
        return None
    eta = find(j, "eta") or {}
    return {"quads": find(j, "quads"), "triangles": find(j, "triangles"), "eta_min": eta.get("min"),
            "eta_mean": eta.get("mean"), "eta_09": eta.get("frac_gt_0_9"), "irregular": find(j, "interior_irregular"),
            "inverted": find(j, "inverted_faces")}


def run_gmsh(name, h, algorithm, recombination, tmp):
    outer, holes, _, _ = DOMAINS[name]
    out = os.path.join(tmp, "%s_%g_gmsh%d.msh" % (name, h, algorithm))
    spec = {"outer": outer, "holes": holes, "h": h, "algorithm": algorithm, "recombination": recombination, "out": out}
    try:
        r = subprocess.run([PY, "-c", GMSH_JOB, json.dumps(spec)], capture_output=True, text=True, timeout=600)
    except subprocess.TimeoutExpired:
        return {"error": "timeout"}
    if r.returncode != 0 or not os.path.exists(out):
        return {"error": "gmsh failed (status %d)" % r.returncode}
    res = quadcheck(out) or {"error": "quadcheck failed"}
    timing = json.loads(r.stdout.strip().splitlines()[-1])
    res["time"], res["cpu"] = timing["time"], timing["cpu"]
    return res


def fmt(x, spec):
    return ("%" + spec) % x if isinstance(x, (int, float)) else "-"


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    binary = sys.argv[1]
    quick = "--quick" in sys.argv
    tmp = tempfile.mkdtemp(prefix="cfqm_bench_quad_")
    rows = []
    only = None
    if "--only" in sys.argv:
        only = sys.argv[sys.argv.index("--only") + 1].split(",")
        unknown = [n for n in only if n not in DOMAINS]
        if unknown:
            sys.stderr.write("bench_quad_mesh.py: unknown domain(s) %s; known: %s\n" % (", ".join(unknown), ", ".join(DOMAINS)))
            return 2
    for name, (outer, holes, tri, sizes) in DOMAINS.items():
        if only is not None and name not in only:
            continue
        for h in (sizes[:1] if quick else sizes):
            msh = os.path.join(tmp, "%s_%g_ours.msh" % (name, h))
            t = time.time()
            out = subprocess.run([binary, name, str(h), "--tri-size", str(tri), "--msh", msh], capture_output=True, text=True)
            ours = json.loads(out.stdout.strip().splitlines()[-1]) if out.stdout.strip() else {"ok": False, "error": out.stderr}
            wall = time.time() - t
            row = {"domain": name, "h": h, "ours": ours, "ours_wall": wall}
            if ours.get("ok"):
                row["ours_qc"] = quadcheck(msh)
            row["gmsh9"] = run_gmsh(name, h, 9, None, tmp)
            row["gmsh6"] = run_gmsh(name, h, 6, 3, tmp)
            rows.append(row)
            sys.stderr.write("done %s h=%g\n" % (name, h))

    print("eta = max(1 - 2/pi max|pi/2 - alpha|, 0) (paper eq. 19); eta_0.9 = fraction of quads with eta > 0.9;")
    print("irr = interior vertices of valence != 4; ours: TFI -> Winslow -> global corner-angle smoothing (LM, 'angles')")
    print("     -> 2 sweeps of local corner-angle moves ('final'); boundary vertices slide on the boundary in both;")
    print("t/quad vs gmsh9 = (our total time / our quads) / (gmsh9 generate time / its quads), < 1: faster per quad;")
    print("cpu/quad vs gmsh9: the same ratio of CPU times (ours: the whole process after start-up, triangulation")
    print("     included; Gmsh: generate(2)); on a loaded machine the wall-clock ratio is noise, the CPU one is not;")
    print("gmsh9 = Mesh.Algorithm 9 + RecombineAll; gmsh6 = Algorithm 6 + RecombinationAlgorithm 3 + RecombineAll.")
    print("Our numbers are re-measured by quadcheck.py (qc) on the written .msh.\n")
    hdr = "%-13s %6s | %-8s %6s %5s %6s | %-19s | %-19s | %-19s | %-19s | %4s %4s | %s"
    print(hdr % ("domain", "h", "mesher", "quads", "tris", "blocks", "eta min/mean/0.9 TFI", "  Winslow", "  angles",
                 "  final (qc)", "irr", "sing", "time s"))
    for r in rows:
        o, qc = r["ours"], r.get("ours_qc") or {}
        if o.get("ok"):
            t = o["time"]
            times = ("field %.2f sing %.3f sep %.2f blocks %.2f mesh %.3f winslow %.2f angles %.2f (%d LM) finish %.2f "
                     "total %.2f") % (t["cross_field"], t["singularities"], t["separatrices"], t["blocks"], t["meshing"],
                                      t["smoothing"], t["angle_smoothing"], o["lm_iterations"],
                                      t["finishing"] - t["angle_smoothing"], t["total"])
            g9 = r["gmsh9"]
            if "error" not in g9 and g9.get("quads"):
                times += "; t/quad vs gmsh9 %.2f" % ((t["total"] / o["quads"]) / (g9["time"] / g9["quads"]))
                if g9.get("cpu"):
                    times += ", cpu/quad %.2f" % ((t["process_cpu"] / o["quads"]) / (g9["cpu"] / g9["quads"]))
            e0, e1, e2 = o["eta_tfi"], o["eta_winslow"], o["eta_angles"]
            print(hdr % (r["domain"], r["h"], "ours", o["quads"], fmt(qc.get("triangles"), "d"), o["blocks"],
                         "%.3f/%.3f/%.1f%%" % (e0["min"], e0["mean"], 100 * e0["frac_gt_0_9"]),
                         "%.3f/%.3f/%.1f%%" % (e1["min"], e1["mean"], 100 * e1["frac_gt_0_9"]),
                         "%.3f/%.3f/%.1f%%" % (e2["min"], e2["mean"], 100 * e2["frac_gt_0_9"]),
                         "%s/%s/%s%%" % (fmt(qc.get("eta_min"), ".3f"), fmt(qc.get("eta_mean"), ".3f"),
                                         fmt(100 * qc["eta_09"] if qc.get("eta_09") is not None else None, ".1f")),
                         fmt(qc.get("irregular"), "d"), o["singularities"], times))
        else:
            print(hdr % (r["domain"], r["h"], "ours", "-", "-", "-", "-", "-", "-", "-", "-", "-",
                         "FAILED: " + str(o.get("error", ""))[:100]))
        for key, label in (("gmsh9", "gmsh9"), ("gmsh6", "gmsh6")):
            g = r[key]
            if "error" in g:
                print(hdr % ("", "", label, "-", "-", "-", "-", "-", "-", "-", "-", "-", g["error"]))
                continue
            print(hdr % ("", "", label, fmt(g.get("quads"), "d"), fmt(g.get("triangles"), "d"), "-", "-", "-", "-",
                         "%s/%s/%s%%" % (fmt(g.get("eta_min"), ".3f"), fmt(g.get("eta_mean"), ".3f"),
                                         fmt(100 * g["eta_09"] if g.get("eta_09") is not None else None, ".1f")),
                         fmt(g.get("irregular"), "d"), "-", "generate(2) %.2f (cpu %.2f)" % (g["time"], g["cpu"])))
    return 0


if __name__ == "__main__":
    sys.exit(main())
