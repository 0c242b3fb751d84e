#!/usr/bin/python3
"""Move some vertices of an OBJ control mesh, keeping every other line as it was (the edit a
modelling tool makes): the vertex order and the faces stay, which `semireg edit --replace-level`
checks.

  bench/move_cage.py IN.obj OUT.obj --zmin Z --rmax R --by DX,DY,DZ

Moves every vertex with z > Z whose distance from the vertical axis through the bounding-box
centre is < R by (DX, DY, DZ). Prints the moved 0-based vertex indices, comma separated (for
render_mesh.py --mark); exits 2 if no vertex matches.
"""
import argparse
import math
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("inp")
    ap.add_argument("out")
    ap.add_argument("--zmin", type=float, required=True)
    ap.add_argument("--rmax", type=float, required=True)
    ap.add_argument("--by", required=True)
    a = ap.parse_args()
    d = [float(x) for x in a.by.split(",")]
    lines = open(a.inp).read().splitlines(keepends=True)
    vs = [[float(x) for x in l.split()[1:4]] for l in lines if l.startswith("v ")]
    cx = (min(v[0] for v in vs) + max(v[0] for v in vs)) / 2
    cy = (min(v[1] for v in vs) + max(v[1] for v in vs)) / 2
    moved, k, out = [], 0, []
    for line in lines:
        if line.startswith("v "):
            x, y, z = vs[k]
            if z > a.zmin and math.hypot(x - cx, y - cy) < a.rmax:
                line = f"v {x + d[0]!r} {y + d[1]!r} {z + d[2]!r}\n"
                moved.append(k)
            k += 1
        out.append(line)
    if not moved:
        sys.exit(f"move_cage: {a.inp}: no vertex with z > {a.zmin} within {a.rmax} of the axis")
    with open(a.out, "w") as fh:
        fh.writelines(out)
    print(",".join(map(str, moved)))


if __name__ == "__main__":
    main()
