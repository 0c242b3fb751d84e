#!/usr/bin/python3
"""Error of the finest limit surface near the sharp edges and on the smooth parts, and where the
worst points are (issue 12).

For each mesh it runs `semireg convert` (defaults, --levels L, plus any extra options), writes the
finest limit surface with `semireg levels --limit`, and measures with `semireg compare`:
  - Hausdorff, RMS (% of the diagonal) and the base's crease coverage from the convert report;
  - "near": the input faces touching an edge sharper than --angle (default 40 deg), "smooth": the
    other faces; mean and max distance from each part's area samples to the limit surface (the
    measure of ConvertCreases.fandisk_near_edge_and_smooth_error..., here for the default base);
  - with --worst N: the N input vertices farthest from
    the limit surface (exact point-triangle distance), each with the closest sharp edge, its
    dihedral angle, how far the finest level's nearest crease edge is from its middle, and the sharp edges at its closest input
    vertex (>= 3: a corner); then the N points of the LIMIT surface farthest from the input
    (`semireg compare --worst N`, its denser sampling: the reading that can exceed the report's
    Hausdorff) with the same columns.
/usr/bin/python3 because numpy is the Debian package.

  bench/near_edge.py [--tool build/tools/semireg] [--levels 5] [--worst N] [--keep DIR]
                     MESH [MESH ...] [-- extra convert options]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import render_mesh  # noqa: E402  (its OBJ/OFF reader)


def read_mesh(path):
    """Vertices, triangles and `t crease` tags (pairs) of an OFF or OBJ file."""
    return render_mesh.read_mesh(path, with_creases=True)


def write_off(path, v, f):
    with open(path, "w") as fh:
        fh.write("OFF\n%d %d 0\n" % (len(v), len(f)))
        fh.writelines("%.17g %.17g %.17g\n" % tuple(p) for p in v)
        fh.writelines("3 %d %d %d\n" % tuple(t) for t in f)


def sharp_edges(v, f, angle):
    """{(a, b): dihedral turning angle in degrees} of the interior edges above `angle`."""
    n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    n /= np.maximum(np.linalg.norm(n, axis=1), 1e-300)[:, None]
    faces_of = {}
    for i, t in enumerate(f):
        for k in range(3):
            faces_of.setdefault(tuple(sorted((t[k], t[(k + 1) % 3]))), []).append(i)
    out = {}
    for e, fs in faces_of.items():
        if len(fs) == 2:
            a = np.degrees(np.arccos(np.clip(n[fs[0]].dot(n[fs[1]]), -1, 1)))
            if a > angle:
                out[e] = a
    return out


def point_triangle_distance(p, a, b, c):
    """Distances from points p (n x 3) to triangles (a, b, c) (m x 3 each): n x m (Ericson)."""
    p = p[:, None, :]
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = (ab * ap).sum(-1), (ac * ap).sum(-1)
    bp = p - b
    d3, d4 = (ab * bp).sum(-1), (ac * bp).sum(-1)
    cp = p - c
    d5, d6 = (ab * cp).sum(-1), (ac * cp).sum(-1)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    denom = np.where(va + vb + vc == 0, 1e-300, va + vb + vc)
    v_, w_ = vb / denom, vc / denom
    q = a + ab * v_[..., None] + ac * w_[..., None]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        t_ab = np.clip(d1 / np.where(d1 - d3 == 0, 1e-300, d1 - d3), 0, 1)
        t_ac = np.clip(d2 / np.where(d2 - d6 == 0, 1e-300, d2 - d6), 0, 1)
        t_bc = np.clip((d4 - d3) / np.where((d4 - d3) + (d5 - d6) == 0, 1e-300,
                                            (d4 - d3) + (d5 - d6)), 0, 1)
    e_ab = a + ab * t_ab[..., None]
    e_ac = a + ac * t_ac[..., None]
    e_bc = b + (c - b) * t_bc[..., None]
    inside = (va >= 0) & (vb >= 0) & (vc >= 0)
    dist = np.linalg.norm(p - q, axis=-1)
    edge = np.minimum(np.minimum(np.linalg.norm(p - e_ab, axis=-1),
                                 np.linalg.norm(p - e_ac, axis=-1)),
                      np.linalg.norm(p - e_bc, axis=-1))
    return np.where(inside, dist, edge)


def distances_to(points, v, f, rows=64):
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    out = np.empty(len(points))
    for i in range(0, len(points), rows):
        out[i:i + rows] = point_triangle_distance(points[i:i + rows], a, b, c).min(axis=1)
    return out


def worst_points(iv, if_, lv, lf, base_v, base_creases, sharp, diag, count, given=None):
    # The input vertices (fandisk's worst points are vertices on its sharp curves), or the
    # given (points, distances), already farthest first.
    if given is None:
        pts = iv
        exact = distances_to(pts, lv, lf)
    else:
        pts, exact = given
    cand = np.arange(len(pts))
    order = np.argsort(-exact, kind="stable")
    sharp_list = list(sharp.keys())
    sa = iv[[e[0] for e in sharp_list]]
    sb = iv[[e[1] for e in sharp_list]]
    crease_a = base_v[[c[0] for c in base_creases]] if base_creases else np.zeros((0, 3))
    crease_b = base_v[[c[1] for c in base_creases]] if base_creases else np.zeros((0, 3))
    degree = {}
    for e in sharp_list:
        for x in e:
            degree[x] = degree.get(x, 0) + 1
    rows, seen = [], []
    for k in order:
        p = pts[cand[k]]
        if any(np.linalg.norm(p - s) < 0.01 * diag for s in seen):
            continue  # one row per spot
        seen.append(p)
        ds = seg_dist(p, sa, sb)
        j = int(np.argmin(ds)) if len(ds) else -1
        e = sharp_list[j] if j >= 0 else None
        mid = 0.5 * (iv[e[0]] + iv[e[1]]) if e else p
        on = seg_dist(mid, crease_a, crease_b).min() if len(crease_a) else np.inf
        closest_v = int(np.argmin(np.linalg.norm(iv - p, axis=1)))
        rows.append((p, 100 * exact[k] / diag, 100 * ds[j] / diag if e else np.inf,
                     sharp[e] if e else 0.0, 100 * on / diag, degree.get(closest_v, 0)))
        if len(rows) == count:
            break
    return rows


def seg_dist(p, a, b):
    ab = b - a
    t = np.clip(((p - a) * ab).sum(1) / np.maximum((ab * ab).sum(1), 1e-300), 0, 1)
    return np.linalg.norm(a + ab * t[:, None] - p, axis=1)


def compare(tool, ref, test, worst=0):
    out = subprocess.run([tool, "compare", ref, test, "--json", "--worst", str(worst)],
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out)


def measure(tool, mesh, levels, extra, work, angle, worst):
    smr, rep = os.path.join(work, "h.smr"), os.path.join(work, "r.json")
    subprocess.run([tool, "convert", mesh, "-o", smr, "--levels", str(levels), "--report", rep,
                    "-q", "--no-warnings"] + extra, check=True)
    with open(rep) as fh:
        r = json.load(fh)
    lim = r["levels"][-1]["limit_error"]
    c = r["base"]["decompose"]["stages"].get("creases", {}) if "decompose" in r["base"] else {}
    lv_dir = os.path.join(work, "lv")
    subprocess.run([tool, "levels", smr, "-o", lv_dir, "--limit", "-q"], check=True)
    limit = os.path.join(lv_dir, "limit.obj")
    iv, if_, _ = read_mesh(mesh)
    sharp = sharp_edges(iv, if_, angle)
    touch = np.array([any(tuple(sorted((t[k], t[(k + 1) % 3]))) in sharp for k in range(3))
                      for t in if_])
    row = {"mesh": os.path.basename(mesh), "hausdorff": lim["hausdorff_percent"],
           "rms": lim["input_to_remesh"]["rms_percent"],
           "covered": c.get("num_covered_edges", "-"), "sharp": c.get("num_sharp_edges", "-"),
           "base_creases": c.get("num_base_creases", "-"), "flips": c.get("num_snap_flips", 0)}
    for name, mask in (("near", touch), ("smooth", ~touch)):
        if not mask.any():
            row[name + "_mean"] = row[name + "_max"] = float("nan")
            continue
        part = os.path.join(work, name + ".off")
        write_off(part, iv, if_[mask])
        t2r = compare(tool, limit, part)["test_to_reference"]
        row[name + "_mean"], row[name + "_max"] = t2r["mean_percent"], t2r["max_percent"]
    if worst:
        # The finest level's crease edges (its control points are close to the surface; the
        # base cage's are moved by the fit).
        bv, _, bc = read_mesh(os.path.join(lv_dir, "level_%d.obj" % (levels - 1)))
        lv, lf, _ = read_mesh(limit)
        diag = np.linalg.norm(iv.max(0) - iv.min(0))
        row["worst"] = worst_points(iv, if_, lv, lf, bv, bc, sharp, diag, worst)
        far = compare(tool, mesh, limit, worst)
        row["limit_hausdorff"] = far["hausdorff_percent"]
        w = far["test_to_reference"]["worst"]
        given = (np.array([q["point"] for q in w]), np.array([q["distance"] for q in w]))
        row["worst_limit"] = worst_points(iv, if_, lv, lf, bv, bc, sharp, diag, worst, given)
    return row


def main():
    argv = sys.argv[1:]
    extra = argv[argv.index("--") + 1:] if "--" in argv else []
    argv = argv[:argv.index("--")] if "--" in argv else argv
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("meshes", nargs="+")
    ap.add_argument("--tool", default="build/tools/semireg")
    ap.add_argument("--levels", type=int, default=5)
    ap.add_argument("--angle", type=float, default=40.0)
    ap.add_argument("--worst", type=int, default=0)
    ap.add_argument("--keep", help="keep the outputs in this folder (one per mesh)")
    a = ap.parse_args(argv)
    print("| mesh | Hausdorff % | RMS % | on a base crease | near mean | near max | smooth mean "
          "| smooth max | near / smooth |")
    print("|---|---|---|---|---|---|---|---|---|")
    for mesh in a.meshes:
        work = tempfile.mkdtemp()
        if a.keep:
            work = os.path.join(a.keep, os.path.splitext(os.path.basename(mesh))[0])
            os.makedirs(work, exist_ok=True)
        r = measure(a.tool, mesh, a.levels, extra, work, a.angle, a.worst)
        cov = ("%s / %s" % (r["covered"], r["sharp"])) if r["sharp"] not in ("-", 0) else "-"
        ratio = r["near_mean"] / r["smooth_mean"] if r["smooth_mean"] > 0 else float("nan")
        print("| %s | %.4f | %.5f | %s | %.5f | %.4f | %.5f | %.4f | %.2f |" % (
            r["mesh"], r["hausdorff"], r["rms"], cov, r["near_mean"], r["near_max"],
            r["smooth_mean"], r["smooth_max"], ratio), flush=True)
        for key, what in (("worst", "input vertex"), ("worst_limit", "limit point")):
            if key not in r:  # without --worst
                continue
            if key == "worst_limit":
                print("|   compare: Hausdorff %.4f %% (its sampling) |" % r["limit_hausdorff"])
            for p, d, ds, ang, on, deg in r.get(key, []):
                print("|   %s (%.4f, %.4f, %.4f) | %.4f | sharp edge at %.4f (%.0f deg), finest "
                      "crease %.4f from its middle, %d sharp edges at the closest vertex |" % (
                          what, p[0], p[1], p[2], d, ds, ang, on, deg), flush=True)


if __name__ == "__main__":
    main()
