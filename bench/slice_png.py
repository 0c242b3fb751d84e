#!/usr/bin/env python3
"""Slice meshes with a plane and draw the cross-sections into one PNG (no dependencies).

  python3 bench/slice_png.py OUT.png --axis z INPUT.off CAGE_BEFORE.obj CAGE_AFTER.obj ...

The plane goes through the first mesh's bounding-box centre, normal to --axis. Each mesh gets a
colour (grey, red, blue, green, ...); the first mesh (the input) is drawn as the reference.
"""
import argparse
import struct
import zlib

COLOURS = [(150, 150, 150), (220, 40, 40), (30, 90, 230), (30, 160, 60), (200, 140, 0)]


def read_mesh(path):
    v, f = [], []
    with open(path) as fh:
        if path.endswith(".off"):
            toks = fh.read().split()
            i = 1 if toks[0].upper().endswith("OFF") else 0
            nv, nf = int(toks[i]), int(toks[i + 1])
            i += 3
            for _ in range(nv):
                v.append(tuple(float(x) for x in toks[i:i + 3]))
                i += 3
            for _ in range(nf):
                n = int(toks[i])
                ids = [int(x) for x in toks[i + 1:i + 1 + n]]
                i += 1 + n
                f += [(ids[0], ids[k], ids[k + 1]) for k in range(1, n - 1)]
        else:
            for line in fh:
                p = line.split()
                if not p:
                    continue
                if p[0] == "v":
                    v.append(tuple(float(x) for x in p[1:4]))
                elif p[0] == "f":
                    ids = [int(x.split("/")[0]) - 1 for x in p[1:]]
                    f += [(ids[0], ids[k], ids[k + 1]) for k in range(1, len(ids) - 1)]
    return v, f


def slice_mesh(v, f, axis, c):
    segs = []
    for t in f:
        pts = [v[i] for i in t]
        d = [p[axis] - c for p in pts]
        cut = []
        for k in range(3):
            a, b = k, (k + 1) % 3
            if (d[a] < 0) != (d[b] < 0):
                s = d[a] / (d[a] - d[b])
                cut.append(tuple(pts[a][m] + s * (pts[b][m] - pts[a][m]) for m in range(3)))
        if len(cut) == 2:
            segs.append(cut)
    return segs


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("meshes", nargs="+")
    ap.add_argument("--axis", default="z", choices="xyz")
    ap.add_argument("--size", type=int, default=700)
    a = ap.parse_args()
    axis = "xyz".index(a.axis)
    u, w = [k for k in range(3) if k != axis]
    meshes = [read_mesh(p) for p in a.meshes]
    v0 = meshes[0][0]
    lo = [min(p[k] for p in v0) for k in range(3)]
    hi = [max(p[k] for p in v0) for k in range(3)]
    c = 0.5 * (lo[axis] + hi[axis])
    ext = max(hi[u] - lo[u], hi[w] - lo[w]) * 1.3
    cu, cw = 0.5 * (lo[u] + hi[u]), 0.5 * (lo[w] + hi[w])
    n = a.size
    img = [[(255, 255, 255)] * n for _ in range(n)]

    def px(p):
        return ((p[u] - cu) / ext + 0.5) * (n - 1), (0.5 - (p[w] - cw) / ext) * (n - 1)

    for mi, (v, f) in enumerate(meshes):
        col = COLOURS[mi % len(COLOURS)]
        for s0, s1 in slice_mesh(v, f, axis, c):
            (x0, y0), (x1, y1) = px(s0), px(s1)
            steps = int(max(abs(x1 - x0), abs(y1 - y0))) + 1
            for i in range(steps + 1):
                t = i / steps
                x, y = int(round(x0 + t * (x1 - x0))), int(round(y0 + t * (y1 - y0)))
                for dx in (0, 1):
                    for dy in (0, 1):
                        if 0 <= x + dx < n and 0 <= y + dy < n:
                            img[y + dy][x + dx] = col
    raw = b"".join(b"\0" + bytes(ch for p in row for ch in p) for row in img)
    chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", n, n, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    open(a.out, "wb").write(png)


if __name__ == "__main__":
    main()
