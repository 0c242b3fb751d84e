#!/usr/bin/python3
"""Render triangle meshes side by side into one PNG: a numpy z-buffer, no GPU, no display.

  bench/render_mesh.py OUT.png PANEL [PANEL ...] [--view AZ,EL] [--up z] [--size 800x600]
                       [--mark I,J,...] [--title T ...]

PANEL is MESH or MESH:CAGE (OBJ or OFF). A cage is drawn as its edges over the surface (hidden
edges are not drawn) and the --mark vertices of the cage as red dots: the vertices an edit moved.
All panels share one orthographic camera framed on the union of their bounding boxes, so a shape
change between panels is a change in the picture. Shading interpolates area-weighted vertex
normals (Phong) with one key and one fill light; 2x supersampling, box-filtered. Written with
zlib (no imaging library). /usr/bin/python3 because numpy is the Debian package.
"""
import argparse
import struct
import zlib

import numpy as np

SS = 2  # supersampling factor
BACKGROUND = np.array([1.0, 1.0, 1.0])
CLAY = np.array([0.78, 0.74, 0.68])


def read_mesh(path, with_creases=False):
    """Vertices (n x 3) and triangles (m x 3, fans for polygons) of an OBJ or OFF file; with
    with_creases also the OBJ's `t crease` tags as (a, b) vertex pairs."""
    v, f, creases = [], [], []
    with open(path) as fh:
        if path.endswith(".off"):
            toks = [t for line in fh for t in line.split("#")[0].split()]
            i = 1 if toks[0].upper().endswith("OFF") else 0
            nv, nf = int(toks[i]), int(toks[i + 1])
            i += 3
            for _ in range(nv):
                v.append([float(x) for x in toks[i:i + 3]])
                i += 3
            # COFF colours follow the coordinates; skip whatever is left on a vertex line
            for _ in range(nf):
                n = int(toks[i])
                ids = [int(x) for x in toks[i + 1:i + 1 + n]]
                i += 1 + n
                f += [[ids[0], ids[k], ids[k + 1]] for k in range(1, n - 1)]
        else:
            for line in fh:
                p = line.split()
                if not p:
                    continue
                if p[0] == "v":
                    v.append([float(x) for x in p[1:4]])
                elif p[0] == "f":
                    ids = [int(x.split("/")[0]) - 1 for x in p[1:]]
                    f += [[ids[0], ids[k], ids[k + 1]] for k in range(1, len(ids) - 1)]
                elif p[0] == "t" and len(p) >= 5 and p[1] == "crease":
                    creases.append((int(p[3]), int(p[4])))
    if not v or not f:
        raise SystemExit(f"render_mesh: {path}: no vertices or no faces")
    if with_creases:
        return np.array(v, float), np.array(f, int), creases
    return np.array(v, float), np.array(f, int)


def view_matrix(az, el, up):
    """Rows: screen right, screen up, towards the viewer (world -> camera rotation)."""
    perm = {"x": [1, 2, 0], "y": [2, 0, 1], "z": [0, 1, 2]}[up]  # world axes as (a, b, up)
    a, e = np.radians(az), np.radians(el)
    fwd = np.array([np.cos(e) * np.sin(a), -np.cos(e) * np.cos(a), np.sin(e)])  # to the viewer
    right = np.array([np.cos(a), np.sin(a), 0.0])
    upv = np.cross(fwd, right)
    r = np.stack([right, upv, fwd])
    inv = np.argsort(perm)
    return r[:, inv]


def vertex_normals(v, f):
    n = np.zeros_like(v)
    fn = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    for k in range(3):
        np.add.at(n, f[:, k], fn)
    return n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)


def shade(n):
    """Two lights on camera-space normals (n x 3), two-sided."""
    n = n * np.where(n[:, 2:3] < 0, -1.0, 1.0)
    key = np.array([-0.45, 0.55, 0.70])
    key /= np.linalg.norm(key)
    fill = np.array([0.6, -0.2, 0.75])
    fill /= np.linalg.norm(fill)
    d = 0.70 * np.clip(n @ key, 0, 1) + 0.25 * np.clip(n @ fill, 0, 1) + 0.18
    h = key + np.array([0, 0, 1.0])
    spec = 0.25 * np.clip(n @ (h / np.linalg.norm(h)), 0, 1) ** 40
    return np.clip(CLAY[None, :] * d[:, None] + spec[:, None], 0, 1)


def rasterise(p, nrm, f, w, h):
    """p: screen coords (x, y pixels, z towards viewer). Colour and depth buffers."""
    zbuf = np.full((h, w), -np.inf)
    nbuf = np.zeros((h, w, 3))
    for tri in f:
        a, b, c = p[tri[0]], p[tri[1]], p[tri[2]]
        x0, x1 = int(max(np.floor(min(a[0], b[0], c[0])), 0)), int(min(np.ceil(max(a[0], b[0], c[0])), w - 1))
        y0, y1 = int(max(np.floor(min(a[1], b[1], c[1])), 0)), int(min(np.ceil(max(a[1], b[1], c[1])), h - 1))
        if x0 > x1 or y0 > y1:
            continue
        den = (b[1] - c[1]) * (a[0] - c[0]) + (c[0] - b[0]) * (a[1] - c[1])
        if abs(den) < 1e-12:
            continue
        xs, ys = np.meshgrid(np.arange(x0, x1 + 1) + 0.5, np.arange(y0, y1 + 1) + 0.5)
        l0 = ((b[1] - c[1]) * (xs - c[0]) + (c[0] - b[0]) * (ys - c[1])) / den
        l1 = ((c[1] - a[1]) * (xs - c[0]) + (a[0] - c[0]) * (ys - c[1])) / den
        l2 = 1 - l0 - l1
        inside = (l0 >= 0) & (l1 >= 0) & (l2 >= 0)
        if not inside.any():
            continue
        z = l0 * a[2] + l1 * b[2] + l2 * c[2]
        sub = zbuf[y0:y1 + 1, x0:x1 + 1]
        win = inside & (z > sub)
        sub[win] = z[win]
        n = l0[..., None] * nrm[tri[0]] + l1[..., None] * nrm[tri[1]] + l2[..., None] * nrm[tri[2]]
        nbuf[y0:y1 + 1, x0:x1 + 1][win] = n[win]
    return zbuf, nbuf


def draw_cage(img, zbuf, p, f, marks, tol, scale):
    """Visible cage edges in dark grey, marked vertices as red discs (both depth-tested)."""
    h, w = zbuf.shape
    edges = np.unique(np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1), axis=0)
    for i, j in edges:
        n = int(np.linalg.norm(p[i, :2] - p[j, :2]) * 2) + 2
        t = np.linspace(0, 1, n)[:, None]
        q = p[i] * (1 - t) + p[j] * t
        for dx in range(-scale // 2 + 1, scale // 2 + 1):  # a line about one output pixel wide
            xs = np.clip((q[:, 0] + dx).astype(int), 0, w - 1)
            ys = np.clip(q[:, 1].astype(int), 0, h - 1)
            vis = q[:, 2] >= zbuf[ys, xs] - tol
            img[ys[vis], xs[vis]] = [0.30, 0.33, 0.45]
    r = 4 * scale
    yy, xx = np.mgrid[-r:r + 1, -r:r + 1]
    disc = xx**2 + yy**2 <= r * r
    for k in marks:
        cx, cy = int(p[k, 0]), int(p[k, 1])
        xs, ys = np.clip(cx + xx[disc], 0, w - 1), np.clip(cy + yy[disc], 0, h - 1)
        if p[k, 2] >= zbuf[cy if 0 <= cy < h else 0, cx if 0 <= cx < w else 0] - tol:
            img[ys, xs] = [0.85, 0.1, 0.1]
        else:  # behind the surface: a hollow marker so the reader still sees where it is
            ring = (xx[disc]**2 + yy[disc]**2) >= (r - scale) ** 2
            img[ys[ring], xs[ring]] = [0.85, 0.1, 0.1]


def write_png(path, rgb):
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[y].tobytes() for y in range(h))
    chunk = lambda t, d: struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)
    png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    with open(path, "wb") as fh:
        fh.write(png)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("panels", nargs="+", help="MESH or MESH:CAGE")
    ap.add_argument("--view", default="30,20", help="azimuth,elevation in degrees")
    ap.add_argument("--up", default="z", choices="xyz")
    ap.add_argument("--size", default="800x600")
    ap.add_argument("--mark", default="", help="0-based cage vertex indices drawn as red dots")
    a = ap.parse_args()
    w, h = (int(x) for x in a.size.split("x"))
    az, el = (float(x) for x in a.view.split(","))
    rot = view_matrix(az, el, a.up)
    marks = [int(x) for x in a.mark.split(",") if x]
    scenes = []
    for spec in a.panels:
        mesh, _, cage = spec.partition(":")
        v, f = read_mesh(mesh)
        c = read_mesh(cage) if cage else None
        if c is not None and marks and max(marks) >= len(c[0]):
            raise SystemExit(f"render_mesh: {cage}: --mark {max(marks)} but {len(c[0])} vertices")
        scenes.append((v, f, c))
    pw, ph = w // len(scenes) * SS, h * SS
    allp = np.concatenate([s[0] for s in scenes] + [s[2][0] for s in scenes if s[2] is not None]) @ rot.T
    lo, hi = allp.min(0), allp.max(0)
    centre = (lo + hi) / 2
    scale = 0.92 * min(pw / (hi[0] - lo[0]), ph / (hi[1] - lo[1]))
    to_screen = lambda x: np.column_stack([
        (x @ rot.T - centre)[:, 0] * scale + pw / 2, ph / 2 - (x @ rot.T - centre)[:, 1] * scale,
        (x @ rot.T - centre)[:, 2] * scale])
    out = []
    for v, f, cage in scenes:
        p = to_screen(v)
        zbuf, nbuf = rasterise(p, vertex_normals(v, f) @ rot.T, f, pw, ph)
        hit = np.isfinite(zbuf)
        nn = nbuf[hit]
        nn /= np.maximum(np.linalg.norm(nn, axis=1, keepdims=True), 1e-300)
        img = np.tile(BACKGROUND, (ph, pw, 1))
        img[hit] = shade(nn)
        if cage is not None:
            draw_cage(img, zbuf, to_screen(cage[0]), cage[1], marks, 0.01 * (hi[2] - lo[2]) * scale, SS)
        out.append(img.reshape(ph // SS, SS, pw // SS, SS, 3).mean(axis=(1, 3)))
    write_png(a.out, (np.concatenate(out, axis=1) * 255 + 0.5).astype(np.uint8))


if __name__ == "__main__":
    main()
