#!/usr/bin/env python3
"""An independent .smr reader, written from docs/format.md alone (issue 18 item 3).

It converts a mesh with `semireg convert`, dumps the levels with `semireg levels`, then parses the
.smr byte by byte with `struct` (no semireg code) and checks what docs/format.md states:
  - magic, version, flags, the scheme/boundary/corner/frame codes, L in 1..8;
  - the counts: F_j = F_0 * 4^j and V_{j+1} = V_j + E_j (E_j counted from level j's faces);
  - base faces in range, finite numbers, colours in [0, 1], provenance JSON with its keys, the
    FNV-1a 64 checksum of every byte before it, no trailing bytes;
  - vertex-major layout: the control points equal the `semireg levels` dumps of every level;
  - the synthesis convention p^j = q^j + F_j(q^j) d^j with q^j = S p^{j-1}, S one Loop step
    written out here by hand (edge 3/8 3/8 1/8 1/8, Loop's vertex beta, boundary 1/2 1/2 and
    1/8 3/4 1/8, base corners pinned): each detail has the length of p^j - q^j (an orthonormal
    frame), and its n component agrees with the outward angle-weighted normal of q^j.
Exit 0 when everything holds, 1 (with the first failure) otherwise.

Usage: smr_reader.py SEMIREG MESH WORKDIR [convert options...]
"""
import json
import math
import os
import struct
import subprocess
import sys

FNV_OFFSET = 0xCBF29CE484222325
FNV_PRIME = 0x100000001B3


def fail(msg):
    print("smr_reader: FAIL: " + msg)
    sys.exit(1)


def check(cond, msg):
    if not cond:
        fail(msg)


def fnv1a64(data):
    h = FNV_OFFSET
    for byte in data:
        h ^= byte
        h = (h * FNV_PRIME) & 0xFFFFFFFFFFFFFFFF
    return h


class Reader:
    def __init__(self, data):
        self.data, self.pos = data, 0

    def take(self, fmt, count=1):
        size = struct.calcsize("<" + fmt) * count
        check(self.pos + size <= len(self.data), "file ends inside a field at byte %d" % self.pos)
        vals = struct.unpack_from("<" + fmt * count, self.data, self.pos)
        self.pos += size
        return vals

    def u32(self):
        return self.take("I")[0]

    def points(self, n, fmt="d"):
        flat = self.take(fmt, 3 * n)
        return [flat[3 * i:3 * i + 3] for i in range(n)]


def read_obj(path):
    verts, faces = [], []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if parts and parts[0] == "v":
                verts.append(tuple(float(x) for x in parts[1:4]))
            elif parts and parts[0] == "f":
                faces.append(tuple(int(x.split("/")[0]) - 1 for x in parts[1:4]))
    return verts, faces


def edges_of(faces):
    """undirected edge -> list of opposite vertices"""
    opp = {}
    for a, b, c in faces:
        for u, v, w in ((a, b, c), (b, c, a), (c, a, b)):
            opp.setdefault((min(u, v), max(u, v)), []).append(w)
    return opp


def sub(p, q):
    return (p[0] - q[0], p[1] - q[1], p[2] - q[2])


def dot(p, q):
    return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]


def cross(p, q):
    return (p[1] * q[2] - p[2] * q[1], p[2] * q[0] - p[0] * q[2], p[0] * q[1] - p[1] * q[0])


def norm(p):
    return math.sqrt(dot(p, p))


def loop_beta(n):
    c = 3.0 / 8.0 + 0.25 * math.cos(2.0 * math.pi / n)
    return (5.0 / 8.0 - c * c) / n


def edge_children(coarse_faces, fine_faces, nv_coarse):
    """(a, b) -> index of its edge vertex, from the children 4f..4f+3 of each coarse face."""
    child = {}
    for f, tri in enumerate(coarse_faces):
        kids = fine_faces[4 * f:4 * f + 4]
        for a, b in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            # the edge vertex of (a, b) lies in the child that holds a and in the child that holds b
            with_a = set(v for k in kids if a in k for v in k if v >= nv_coarse)
            with_b = set(v for k in kids if b in k for v in k if v >= nv_coarse)
            common = with_a & with_b
            check(len(common) == 1, "face %d: no unique edge vertex for edge (%d, %d)" % (f, a, b))
            e = common.pop()
            key = (min(a, b), max(a, b))
            check(child.setdefault(key, e) == e, "edge (%d, %d) has two edge vertices" % key)
    return child


def loop_step(coarse, faces, fine_count, child, corners, sharp=frozenset()):
    """q = S p: one Loop step by the hand masks. `sharp`: the infinitely sharp crease edges
    (min, max) of this level. OpenSubdiv's rules (Sdc, infinitely sharp only): boundary edges
    are sharp too; a vertex with two sharp edges takes the crease mask, with more (or tagged
    or pinned) it stays, with fewer (a dart) it is smooth; a sharp edge's vertex is its midpoint."""
    opp = edges_of(faces)
    nv = len(coarse)
    nbr = [set() for _ in range(nv)]
    bnd = [set() for _ in range(nv)]
    for (a, b), o in opp.items():
        nbr[a].add(b)
        nbr[b].add(a)
        if len(o) == 1 or (a, b) in sharp:
            bnd[a].add(b)
            bnd[b].add(a)
    q = [None] * fine_count
    for v in range(nv):
        if v in corners or len(bnd[v]) > 2:
            q[v] = coarse[v]
        elif len(bnd[v]) == 2:
            u, w = sorted(bnd[v])
            q[v] = tuple(0.75 * coarse[v][c] + 0.125 * (coarse[u][c] + coarse[w][c]) for c in range(3))
        else:
            n = len(nbr[v])
            be = loop_beta(n)
            q[v] = tuple((1 - n * be) * coarse[v][c] + be * sum(coarse[u][c] for u in nbr[v]) for c in range(3))
    for (a, b), o in opp.items():
        if len(o) == 1 or (a, b) in sharp:
            p = tuple(0.5 * (coarse[a][c] + coarse[b][c]) for c in range(3))
        else:
            p = tuple(0.375 * (coarse[a][c] + coarse[b][c]) + 0.125 * (coarse[o[0]][c] + coarse[o[1]][c])
                      for c in range(3))
        q[child[(a, b)]] = p
    check(all(x is not None for x in q), "a vertex of the finer level is neither old nor an edge vertex")
    return q


def angle_weighted_normals(pts, faces):
    acc = [[0.0, 0.0, 0.0] for _ in pts]
    for tri in faces:
        for k in range(3):
            v, u, w = tri[k], tri[(k + 1) % 3], tri[(k + 2) % 3]
            e1, e2 = sub(pts[u], pts[v]), sub(pts[w], pts[v])
            n = cross(e1, e2)
            ln, l1, l2 = norm(n), norm(e1), norm(e2)
            if ln == 0 or l1 == 0 or l2 == 0:
                continue
            ang = math.acos(max(-1.0, min(1.0, dot(e1, e2) / (l1 * l2))))
            for c in range(3):
                acc[v][c] += ang * n[c] / ln
    return [tuple(x / norm(a) for x in a) if norm(a) > 0 else (0.0, 0.0, 0.0) for a in acc]


def main():
    if len(sys.argv) < 4:
        print(__doc__)
        sys.exit(2)
    semireg, mesh, work = sys.argv[1], sys.argv[2], sys.argv[3]
    extra = sys.argv[4:]
    os.makedirs(work, exist_ok=True)
    smr = os.path.join(work, "h.smr")
    dump = os.path.join(work, "levels")
    subprocess.run([semireg, "convert", mesh, "-o", smr] + extra, check=True, stderr=subprocess.DEVNULL)
    subprocess.run([semireg, "levels", smr, "-o", dump], check=True, stderr=subprocess.DEVNULL)

    data = open(smr, "rb").read()
    r = Reader(data)
    check(r.take("8s")[0] == b"SEMIREGH", "magic")
    version = r.u32()
    check(version in (1, 2), "version %d (1 or 2)" % version)
    flags = r.u32()
    check(flags & ~3 == 0, "flags has unknown bits: %#x" % flags)
    check(flags & 2, "semireg convert writes the control-point block (flag bit 1)")
    check(r.u32() == 1, "scheme (1 = Loop)")
    check(r.u32() == 2, "boundary (2 = EDGE_AND_CORNER)")
    check(r.u32() == 1, "corners (1 = pinned)")
    check(r.u32() == 1, "frames (1)")
    levels = r.u32()
    check(1 <= levels <= 8, "L = %d outside 1..8" % levels)
    v0, f0 = r.u32(), r.u32()
    nv = list(r.take("I", levels))
    nf = list(r.take("I", levels))
    check(nv[0] == v0 and nf[0] == f0, "per-level counts start with V_0, F_0")
    for j in range(levels):
        check(nf[j] == f0 * 4 ** j, "F_%d = %d, not F_0 * 4^%d" % (j, nf[j], j))
    flat = r.take("I", 3 * f0)
    base_faces = [tuple(flat[3 * i:3 * i + 3]) for i in range(f0)]
    check(all(0 <= v < v0 for t in base_faces for v in t), "a base face index out of range")
    base = r.points(v0)
    creases, corner_tags = [], []
    if version >= 2:  # crease and corner tags of the base
        for _ in range(r.u32()):
            a, b, s = r.take("IId")
            check(a < v0 and b < v0 and a != b and math.isfinite(s) and s >= 0, "a crease tag")
            creases.append((a, b, s))
        for _ in range(r.u32()):
            v, s = r.take("Id")
            check(v < v0 and math.isfinite(s) and s >= 0, "a corner tag")
            corner_tags.append((v, s))
    # This reader's Loop step has OpenSubdiv's rules for infinitely sharp tags (sharpness >= 10)
    # only; semi-sharp ones decay per level with blended masks, which it does not implement.
    check(all(s >= 10 for _, _, s in creases) and all(s >= 10 for _, s in corner_tags),
          "semi-sharp crease or corner tags: not checked by this reader")
    details = [None] + [r.points(nv[j]) for j in range(1, levels)]
    control = [r.points(nv[j]) for j in range(levels)]
    colours = r.points(nv[-1], "f") if flags & 1 else None
    plen = r.u32()
    prov = json.loads(r.take("%ds" % plen)[0].decode("utf-8"))
    body_end = r.pos
    checksum = r.take("Q")[0]
    check(r.pos == len(data), "%d trailing bytes" % (len(data) - r.pos))
    check(checksum == fnv1a64(data[:body_end]), "checksum is not FNV-1a 64 of the bytes before it")
    for key in ("input_file", "input_hash", "version", "writer", "options"):
        check(key in prov, "provenance lacks '%s'" % key)
    check(prov["input_hash"].startswith("fnv1a64:") and len(prov["input_hash"]) == 8 + 16, "input_hash form")
    check(prov["input_hash"] == "fnv1a64:%016x" % fnv1a64(open(mesh, "rb").read()), "input_hash of the input file")
    every = [x for pts in [base] + details[1:] + control for p in pts for x in p]
    check(all(math.isfinite(x) for x in every), "a non-finite number")
    if colours is not None:
        check(all(0.0 <= x <= 1.0 for p in colours for x in p), "a colour outside [0, 1]")

    # Layout: every level's control points are the `semireg levels` dump, vertex-major.
    faces = []
    for j in range(levels):
        verts, fj = read_obj(os.path.join(dump, "level_%d.obj" % j))
        check(len(verts) == nv[j] and len(fj) == nf[j], "level %d dump counts" % j)
        worst = max(norm(sub(a, b)) for a, b in zip(verts, control[j]))
        check(worst < 1e-12, "level %d control points differ from the dump by %g" % (j, worst))
        faces.append(fj)
    check(faces[0] == base_faces, "level 0 faces are the base faces")
    check(base == control[0], "base positions are the level-0 control points")
    for j in range(levels - 1):
        check(nv[j + 1] == nv[j] + len(edges_of(faces[j])), "V_%d != V_%d + E_%d" % (j + 1, j, j))

    # Corners: boundary vertices of the base with one incident face.
    opp0 = edges_of(base_faces)
    on_bnd = set(v for e, o in opp0.items() if len(o) == 1 for v in e)
    count = {}
    for t in base_faces:
        for v in t:
            count[v] = count.get(v, 0) + 1
    corners = set(v for v in on_bnd if count[v] == 1) | set(v for v, _ in corner_tags)
    # The crease edges of level 0; each level's are the two halves of the coarser level's.
    sharp = set((min(a, b), max(a, b)) for a, b, _ in creases)
    check(all(e in opp0 for e in sharp), "a crease tag on no base edge")

    # Synthesis convention, level by level.
    diag = norm(sub(tuple(max(p[c] for p in base) for c in range(3)), tuple(min(p[c] for p in base) for c in range(3))))
    checked = 0
    for j in range(1, levels):
        child = edge_children(faces[j - 1], faces[j], nv[j - 1])
        q = loop_step(control[j - 1], faces[j - 1], nv[j], child, corners, sharp)
        sharp = set((min(x, child[e]), max(x, child[e])) for e in sharp for x in e)
        on_crease = set(v for e in sharp for v in e)  # two normals there: not in the share below
        normals = angle_weighted_normals(q, faces[j])
        agree = significant = 0
        for v in range(nv[j]):
            e = sub(control[j][v], q[v])
            d = details[j][v]
            le, ld = norm(e), norm(d)
            check(abs(le - ld) <= 1e-9 * diag + 1e-9 * le,
                  "level %d vertex %d: |d| = %.17g but |p - Sp| = %.17g (not an orthonormal frame of q)" % (j, v, ld, le))
            if le > 1e-9 * diag and v not in on_crease:
                significant += 1
                agree += abs(d[2] - dot(e, normals[v])) <= 0.25 * le
        check(significant > 0, "level %d: no detail to check" % j)
        share = agree / significant
        print("smr_reader: level %d: %d vertices, %d nonzero details, |d| = |p - Sp| for all, n component "
              "within 0.25 |e| of the angle-weighted normal's for %.1f %%" % (j, nv[j], significant, 100 * share))
        check(share >= 0.9, "level %d: the detail's n component follows the outward normal for only %.1f %%" % (j, 100 * share))
        checked += nv[j]
    print("smr_reader: ok: %s, L = %d, V = %s, F = %s, %d bytes, %d details checked, colours %s, "
          "%d crease and %d corner tags" % (os.path.basename(mesh), levels, nv, nf, len(data), checked,
                                          "yes" if colours else "no", len(creases), len(corner_tags)))


if __name__ == "__main__":
    main()
