#!/usr/bin/env python3
"""Catalog weld sweep (issue 11): convert every mesh of data/meshes (defaults, L levels), write
the finest control mesh, weld exactly coincident vertices (what a boolean or STL tool does) and
compare its topology with the input's: Euler characteristic, boundary loops, components (of the
input as `semireg info` reports them). A coincident pair of samples welds into a pinch and
changes these counts.

  python3 bench/weld_sweep.py --tool build/tools/semireg [--levels 5] [--timeout 120]
      [--meshes a.off,b.off] [--out out/weld] [-- convert args]

Prints a markdown table; exits 1 when a mesh that converts does not weld to the input's
topology. Meshes that do not convert (exit 3/4, timeouts) are listed, not failed.
"""
import argparse
import os
import subprocess
import sys
import time
from collections import defaultdict


def info_fields(tool, path):
    r = subprocess.run([tool, "info", path], capture_output=True, text=True)
    if r.returncode != 0:
        return None
    out = {}
    for line in r.stdout.splitlines():
        parts = line.split(None, 1)
        for key in ("components", "euler characteristic", "boundary loops", "faces"):
            if line.startswith(key + " "):
                out[key] = line[len(key):].strip().split()[0]
    return out


def welded_topology(obj):
    pos, faces = {}, []
    index = []
    for line in open(obj):
        if line.startswith("v "):
            key = tuple(line.split()[1:4])
            index.append(pos.setdefault(key, len(pos)))
        elif line.startswith("f "):
            faces.append([index[int(t.split("/")[0]) - 1] for t in line.split()[1:4]])
    edges = defaultdict(int)
    for f in faces:
        for k in range(3):
            a, b = f[k], f[(k + 1) % 3]
            edges[(min(a, b), max(a, b))] += 1
    used = {v for f in faces for v in f}
    chi = len(used) - len(edges) + len(faces)
    # components (union-find over face vertices) and boundary loops (boundary-edge cycles)
    parent = list(range(len(pos)))

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x
    for f in faces:
        for v in f[1:]:
            parent[find(v)] = find(f[0])
    comps = len({find(v) for v in used})
    bparent = {}

    def bfind(x):
        while bparent[x] != x:
            bparent[x] = bparent[bparent[x]]
            x = bparent[x]
        return x
    for (a, b), n in edges.items():
        if n == 1:
            bparent.setdefault(a, a)
            bparent.setdefault(b, b)
            bparent[bfind(a)] = bfind(b)
    loops = len({bfind(v) for v in bparent})
    nonmanifold = sum(1 for n in edges.values() if n > 2)
    return {"components": str(comps), "euler characteristic": str(chi),
            "boundary loops": str(loops), "coincident": len(index) - len(pos),
            "nonmanifold_edges": nonmanifold}


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1:]
    p = argparse.ArgumentParser()
    p.add_argument("--tool", required=True)
    p.add_argument("--levels", default="5")
    p.add_argument("--timeout", type=int, default=120)
    p.add_argument("--mesh-dir", default="data/meshes")
    p.add_argument("--meshes")
    p.add_argument("--out", default="out/weld")
    a = p.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    mesh_ext = (".off", ".obj", ".ply", ".stl")
    names = a.meshes.split(",") if a.meshes else sorted(
        n for n in os.listdir(a.mesh_dir) if n.lower().endswith(mesh_ext))
    print("| mesh | faces | input chi / loops / comp. | convert | seconds | "
          "welded chi / loops / comp. | coincident | non-manifold edges | kept |")
    print("|---|---|---|---|---|---|---|---|---|")
    bad = 0
    for name in names:
        mesh = os.path.join(a.mesh_dir, name)
        stem = os.path.splitext(name)[0]
        inp = info_fields(a.tool, mesh)
        if inp is None or len(inp) < 4:
            print(f"| {name} | - | unreadable | - | - | - | - | - | - |", flush=True)
            continue
        smr = os.path.join(a.out, stem + ".smr")
        start = time.monotonic()
        try:
            r = subprocess.run([a.tool, "-q", "convert", mesh, "--levels", a.levels, "-o", smr,
                                "--errors", "none"] + extra, capture_output=True, text=True,
                               timeout=a.timeout)
            code = r.returncode
        except subprocess.TimeoutExpired:
            code = "timeout"
        secs = f"{time.monotonic() - start:.1f}"
        t = f"{inp['faces']} | {inp['euler characteristic']} / {inp['boundary loops']} / " \
            f"{inp['components']}"
        if code != 0:
            print(f"| {name} | {t} | exit {code} | {secs} | - | - | - | - |", flush=True)
            continue
        lv = os.path.join(a.out, stem + "_levels")
        subprocess.run([a.tool, "-q", "levels", smr, "-o", lv, "--level",
                        str(int(a.levels) - 1), "--no-normals"], capture_output=True)
        w = welded_topology(os.path.join(lv, f"level_{int(a.levels) - 1}.obj"))
        kept = all(w[k] == inp[k] for k in ("euler characteristic", "boundary loops",
                                            "components"))
        bad += 0 if kept else 1
        wt = f"{w['euler characteristic']} / {w['boundary loops']} / {w['components']}"
        print(f"| {name} | {t} | ok | {secs} | {wt} | {w['coincident']} | {w['nonmanifold_edges']} | "
              f"{'yes' if kept else 'NO'} |", flush=True)
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
