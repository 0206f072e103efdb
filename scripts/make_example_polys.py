#!/usr/bin/env python3
"""Writes the example domains of examples/Cross_field_quad_meshing/data as Triangle .poly files.

The geometry is that of the team's bench domains (their Gmsh .geo sources): circles become regular
polygons with a vertex every 2 degrees or so. Run from the repository root."""
import math, os

def circle(cx, cy, r, n):
    return [(cx + r * math.cos(2 * math.pi * k / n), cy + r * math.sin(2 * math.pi * k / n)) for k in range(n)]

def write_poly(path, title, loops, holes):
    pts, segs = [], []
    for loop in loops:
        base = len(pts)
        pts.extend(loop)
        segs.extend((base + i, base + (i + 1) % len(loop)) for i in range(len(loop)))
    with open(path, "w") as f:
        f.write("# %s\n# written by scripts/make_example_polys.py\n" % title)
        f.write("%d 2 0 0\n" % len(pts))
        for i, (x, y) in enumerate(pts):
            f.write("%d %.17g %.17g\n" % (i + 1, x, y))
        f.write("%d 0\n" % len(segs))
        for i, (a, b) in enumerate(segs):
            f.write("%d %d %d\n" % (i + 1, a + 1, b + 1))
        f.write("%d\n" % len(holes))
        for i, (x, y) in enumerate(holes):
            f.write("%d %.17g %.17g\n" % (i + 1, x, y))

out = "examples/Cross_field_quad_meshing/data"
os.makedirs(out, exist_ok=True)
disks = [(0.80, 0.70, 0.30), (1.90, 1.25, 0.40), (2.95, 0.60, 0.25), (3.30, 1.40, 0.30)]
write_poly(os.path.join(out, "plate4holes.poly"), "plate [0,4]x[0,2] with 4 circular holes (chi = -3)",
           [[(0, 0), (4, 0), (4, 2), (0, 2)]] + [circle(x, y, r, max(24, int(2 * math.pi * r / 0.02))) for x, y, r in disks],
           [(x, y) for x, y, _ in disks])
write_poly(os.path.join(out, "disk.poly"), "unit disk (chi = 1)", [circle(0, 0, 1, 180)], [])
write_poly(os.path.join(out, "lshape.poly"), "L-shape [0,2]^2 minus [1,2]^2 (chi = 1)",
           [[(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]], [])
