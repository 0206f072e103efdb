#!/usr/bin/env python3
"""Surface quad-mesh benchmark: `cfqm mesh` against Gmsh on the same triangle meshes.

usage: bench_surface_mesh.py CFQM_BINARY [--quick] [--only NAME[,NAME...]]

Surfaces: the team's bench surfaces (sphere, torus, open cylinder, hemisphere; small.off and, without --quick,
large.msh) and every public one (data/public/surfaces/*/*.off|obj|ply). A surface that `cfqm mesh` fails on gets
a FAILED row with its error (most public surfaces still fail at the block decomposition), so the table shows where
Gmsh meshes and we do not.
For every surface, h = its mean edge length (cfqm's default size):
  * ours: `cfqm mesh SURFACE -o F.msh --report F.json`; the stage times come from the report, quads, eta and
    irregular vertices from quadcheck.py on the .msh (with --domain SURFACE: distance to the input);
  * Gmsh (the `gmsh` module of /usr/bin/python3): the triangle mesh merged (as STL), classifySurfaces(40 deg,
    boundary, for reparametrization, curve angle 180 deg) + createGeometry, mesh size h, then
    gmsh9 = Mesh.Algorithm 9 (packing of parallelograms) + RecombinationAlgorithm 3 (blossom full-quad) +
    RecombineAll, and gmsh6 = Algorithm 6 + RecombinationAlgorithm 3 + RecombineAll. Each Gmsh run is a
    subprocess (a failure is reported, not fatal).
eta = max(1 - 2/pi max|pi/2 - alpha_i|, 0) (paper eq. 19) with 3D corner angles, as quadcheck.py computes it.
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SHARED = os.environ.get("CFQM_SHARED_DIR", os.path.join(HERE, "..", "..", "shared"))
QUADCHECK = os.path.join(SHARED, "tools", "quadcheck.py")
PY = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable

BENCH = [("sphere", "small"), ("torus", "small"), ("cylinder", "small"), ("hemisphere", "small"),
         ("sphere", "large"), ("torus", "large"), ("cylinder", "large"), ("hemisphere", "large")]
PUBLIC_DIR = os.path.join(SHARED, "data", "public", "surfaces")

GMSH_JOB = r'''
import gmsh, json, math, sys, time
spec = json.loads(sys.argv[1])
gmsh.initialize()
gmsh.option.setNumber("General.Terminal", 0)
gmsh.merge(spec["stl"])
t = time.time()
gmsh.model.mesh.classifySurfaces(40 * math.pi / 180, True, True, math.pi)
gmsh.model.mesh.createGeometry()
gmsh.model.geo.synchronize()
h = spec["h"]
gmsh.option.setNumber("Mesh.MeshSizeMin", h)
gmsh.option.setNumber("Mesh.MeshSizeMax", h)
gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 0)
gmsh.option.setNumber("Mesh.Algorithm", spec["algorithm"])
gmsh.option.setNumber("Mesh.RecombineAll", 1)
gmsh.option.setNumber("Mesh.RecombinationAlgorithm", spec["recombination"])
gmsh.model.mesh.generate(2)
elapsed = time.time() - t
gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
gmsh.write(spec["out"])
gmsh.finalize()
print(json.dumps({"time": elapsed}))
'''


def read_off_obj(path):
    """vertices and triangles of an ASCII OFF or OBJ file (polygons fanned)."""
    with open(path, "rb") as f:
        text = f.read().decode("latin-1").replace("\r", "")
    V, F = [], []
    if path.lower().endswith(".obj"):
        for line in text.split("\n"):
            t = line.split()
            if not t:
                continue
            if t[0] == "v":
                V.append(tuple(float(x) for x in t[1:4]))
            elif t[0] == "f":
                ids = [int(x.split("/")[0]) for x in t[1:]]
                ids = [i - 1 if i > 0 else len(V) + i for i in ids]
                F.append(ids)
    else:
        toks = []
        for line in text.split("\n"):
            line = line.split("#")[0]
            toks.extend(line.split())
        assert toks[0].upper().endswith("OFF")
        nv, nf = int(toks[1]), int(toks[2])
        k = 4
        for _ in range(nv):
            V.append(tuple(float(x) for x in toks[k:k + 3]))
            k += 3
        for _ in range(nf):
            n = int(toks[k])
            F.append([int(x) for x in toks[k + 1:k + 1 + n]])
            k += 1 + n
    T = []
    for f in F:
        for i in range(1, len(f) - 1):
            T.append((f[0], f[i], f[i + 1]))
    return V, T


def read_ply(path):
    """vertices and triangles of a PLY file (ascii or binary_little_endian; polygons fanned)."""
    import struct
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header") + len(b"end_header")
    end = data.index(b"\n", end) + 1
    header = data[:end].decode("latin-1").split("\n")
    fmt, elements = None, []
    for line in header:
        t = line.split()
        if not t:
            continue
        if t[0] == "format":
            fmt = t[1]
        elif t[0] == "element":
            elements.append([t[1], int(t[2]), []])
        elif t[0] == "property":
            elements[-1][2].append(t[1:])
    sizes = {"char": "b", "uchar": "B", "int8": "b", "uint8": "B", "short": "h", "ushort": "H", "int16": "h",
             "uint16": "H", "int": "i", "uint": "I", "int32": "i", "uint32": "I", "float": "f", "float32": "f",
             "double": "d", "float64": "d"}
    V, F = [], []
    if fmt == "ascii":
        toks = data[end:].decode("latin-1").split()
        k = 0
        for name, n, props in elements:
            for _ in range(n):
                vals = []
                for p in props:
                    if p[0] == "list":
                        m = int(toks[k]); k += 1
                        vals.append([int(x) for x in toks[k:k + m]]); k += m
                    else:
                        vals.append(float(toks[k])); k += 1
                if name == "vertex":
                    V.append(tuple(vals[:3]))
                elif name == "face":
                    F.append(vals[0])
    elif fmt == "binary_little_endian":
        k = end
        for name, n, props in elements:
            for _ in range(n):
                vals = []
                for p in props:
                    if p[0] == "list":
                        c, e = "<" + sizes[p[1]], "<" + sizes[p[2]]
                        m = struct.unpack_from(c, data, k)[0]; k += struct.calcsize(c)
                        vals.append(list(struct.unpack_from("<%d%s" % (m, sizes[p[2]]), data, k)))
                        k += m * struct.calcsize(e)
                    else:
                        c = "<" + sizes[p[0]]
                        vals.append(struct.unpack_from(c, data, k)[0]); k += struct.calcsize(c)
                if name == "vertex":
                    V.append(tuple(float(x) for x in vals[:3]))
                elif name == "face":
                    F.append(vals[0])
    else:
        raise ValueError("%s: PLY format %s not read by this script" % (path, fmt))
    return V, [(f[0], f[i], f[i + 1]) for f in F for i in range(1, len(f) - 1)]


def read_surface(path):
    """vertices and triangles of an OFF, OBJ, PLY or Gmsh MSH (through quadcheck.py's reader) file."""
    low = path.lower()
    if low.endswith(".ply"):
        return read_ply(path)
    if low.endswith(".msh"):
        sys.path.insert(0, os.path.dirname(QUADCHECK))
        import quadcheck as qc
        m = qc.read_mesh(path)
        return [tuple(p) for p in m.points], [tuple(f) for f in m.faces if len(f) == 3]
    return read_off_obj(path)


def write_off(V, T, path):
    with open(path, "w") as f:
        f.write("OFF\n%d %d 0\n" % (len(V), len(T)))
        for p in V:
            f.write("%.17g %.17g %.17g\n" % tuple(p))
        for t in T:
            f.write("3 %d %d %d\n" % tuple(t))


def write_stl(V, T, path):
    with open(path, "w") as f:
        f.write("solid s\n")
        for a, b, c in T:
            f.write("facet normal 0 0 0\nouter loop\n")
            for v in (a, b, c):
                f.write("vertex %.17g %.17g %.17g\n" % V[v])
            f.write("endloop\nendfacet\n")
        f.write("endsolid s\n")


def mean_edge(V, T):
    E = set()
    for a, b, c in T:
        for u, v in ((a, b), (b, c), (c, a)):
            E.add((min(u, v), max(u, v)))
    return sum(math.dist(V[u], V[v]) for u, v in E) / len(E)


def quadcheck(msh, ref):
    js = msh + ".json"
    subprocess.run([PY, QUADCHECK, msh, "--domain", ref, "--json", js], capture_output=True, text=True)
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
            "flips": find(j, "normal_flips"), "bad": find(j, "bad_quads"), "chi": find(j, "chi")}


def run_gmsh(stl, h, algorithm, recombination, out):
    spec = {"stl": stl, "h": h, "algorithm": algorithm, "recombination": recombination, "out": out}
    try:
        r = subprocess.run([PY, "-c", GMSH_JOB, json.dumps(spec)], capture_output=True, text=True, timeout=900)
    except subprocess.TimeoutExpired:
        return {"error": "timeout"}
    if r.returncode != 0 or not os.path.exists(out):
        return {"error": "gmsh failed (status %d)" % r.returncode}
    return {"time": json.loads(r.stdout.strip().splitlines()[-1])["time"]}


def fmt(x, spec):
    return ("%" + spec) % x if isinstance(x, (int, float)) and not isinstance(x, bool) else "-"


def eta_str(q):
    q = q or {}
    return "%s/%s/%s%%" % (fmt(q.get("eta_min"), ".3f"), fmt(q.get("eta_mean"), ".3f"),
                           fmt(100 * q["eta_09"] if q.get("eta_09") is not None else None, ".1f"))


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    binary = sys.argv[1]
    quick = "--quick" in sys.argv
    only = None
    if "--only" in sys.argv:
        only = set(sys.argv[sys.argv.index("--only") + 1].split(","))
    tmp = tempfile.mkdtemp(prefix="cfqm_bench_surface_")
    inputs = []
    for name, size in BENCH:
        if quick and size == "large":
            continue
        ext = ".off" if size == "small" else ".msh"
        inputs.append(("%s/%s" % (name, size), os.path.join(SHARED, "data", "bench", "surfaces", name, size + ext)))
    public = []
    if os.path.isdir(PUBLIC_DIR):
        for d in sorted(os.listdir(PUBLIC_DIR)):
            for f in sorted(os.listdir(os.path.join(PUBLIC_DIR, d))):
                if f.lower().rsplit(".", 1)[-1] in ("off", "obj", "ply"):
                    public.append(os.path.join(PUBLIC_DIR, d, f))
    for p in public:
        inputs.append((os.path.basename(p).rsplit(".", 1)[0][:14] + " (public)", p))
    rows = []
    for label, path in inputs:
        key = label.split(" ")[0].replace("/", "_")
        if only and label.split(" ")[0] not in only and key not in only:
            continue
        if not os.path.exists(path):
            sys.stderr.write("missing %s\n" % path)
            continue
        V, T = read_surface(path)
        h = mean_edge(V, T)
        ref = os.path.join(tmp, key + "_input.off")  # the input as OFF, for quadcheck.py --domain
        write_off(V, T, ref)
        row = {"surface": label, "triangles": len(T), "h": h}
        msh, rep = os.path.join(tmp, key + "_ours.msh"), os.path.join(tmp, key + "_ours.json")
        t = time.time()
        out = subprocess.run([binary, "mesh", path, "-o", msh, "--report", rep, "--quiet"], capture_output=True, text=True)
        row["ours_wall"] = time.time() - t
        if out.returncode == 0:
            with open(rep) as f:
                row["ours"] = json.load(f)
            row["ours_qc"] = quadcheck(msh, ref)
        else:
            row["ours_error"] = (out.stderr.strip().splitlines() or ["?"])[-1]
        stl = os.path.join(tmp, key + ".stl")
        write_stl(V, T, stl)
        for gkey, alg in (("gmsh9", 9), ("gmsh6", 6)):
            g_out = os.path.join(tmp, key + "_" + gkey + ".msh")
            g = run_gmsh(stl, h, alg, 3, g_out)
            if "error" not in g:
                g["qc"] = quadcheck(g_out, ref)
            row[gkey] = g
        rows.append(row)
        sys.stderr.write("done %s\n" % label)

    print("h = mean edge length of the input; eta = max(1 - 2/pi max|pi/2 - alpha|, 0) (paper eq. 19, 3D angles);")
    print("eta_0.9 = fraction of quads with eta > 0.9; irr = interior vertices of valence != 4 (sing = interior")
    print("singularities of the cross field); all quad numbers re-measured by quadcheck.py on the written .msh.")
    print("gmsh9 = classifySurfaces + createGeometry + Mesh.Algorithm 9 + RecombinationAlgorithm 3 (blossom full-quad);")
    print("gmsh6 = the same with Algorithm 6. Times: ours per stage from the report, Gmsh classify + generate(2).\n")
    hdr = "%-20s %6s %6s | %-6s %6s %5s | %-19s | %4s %4s | %5s %4s | %s"
    print(hdr % ("surface", "tris", "h", "mesher", "quads", "tris", "eta min/mean/0.9", "irr", "sing", "flips", "chi", "time s"))
    for r in rows:
        if "ours" in r:
            o, qc = r["ours"], r.get("ours_qc") or {}
            t = o.get("timings_seconds", {})
            times = "field %.2f sing %.2f sep %.2f blocks %.2f mesh %.2f smooth %.2f total %.2f (wall %.2f)" % (
                t.get("cross_field", 0), t.get("singularities", 0), t.get("separatrices", 0), t.get("blocks", 0),
                t.get("meshing", 0), t.get("smoothing", 0), t.get("total", 0), r["ours_wall"])
            print(hdr % (r["surface"], r["triangles"], "%.3g" % r["h"], "ours", fmt(qc.get("quads"), "d"),
                         fmt(qc.get("triangles"), "d"), eta_str(qc), fmt(qc.get("irregular"), "d"),
                         fmt(o.get("quad_mesh", {}).get("interior_singularities"), "d"), fmt(qc.get("flips"), "d"),
                         fmt(qc.get("chi"), "d"), times))
        else:
            print(hdr % (r["surface"], r["triangles"], "%.3g" % r["h"], "ours", "-", "-", "-", "-", "-", "-", "-",
                         "FAILED: " + r.get("ours_error", "")[:110]))
        for gkey in ("gmsh9", "gmsh6"):
            g = r[gkey]
            if "error" in g:
                print(hdr % ("", "", "", gkey, "-", "-", "-", "-", "-", "-", "-", g["error"]))
                continue
            qc = g.get("qc") or {}
            print(hdr % ("", "", "", gkey, fmt(qc.get("quads"), "d"), fmt(qc.get("triangles"), "d"), eta_str(qc),
                         fmt(qc.get("irregular"), "d"), "-", fmt(qc.get("flips"), "d"), fmt(qc.get("chi"), "d"),
                         "%.2f" % g["time"]))
    return 0


if __name__ == "__main__":
    sys.exit(main())
