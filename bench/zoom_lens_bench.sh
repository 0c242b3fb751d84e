#!/bin/sh
# Zoom-lens benchmark (issue 5, paper §5): `semireg convert` of a mesh (default bunny00.off,
# L = 6) without and with the zoom lens. Undersampling measure: largest and 99th-percentile
# finest-level face area over the median (control mesh of the finest level); the error in the
# masked region: input lens faces (the lens submesh dumped by the decomposition) to the finest
# control mesh and to the limit surface, percent of the input's bounding-box diagonal.
# Usage: bench/zoom_lens_bench.sh [BUILD_DIR] [MESH] [ZOOM_FACTOR]   (default build, bunny00, 8)
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
mesh=${2:-$here/data/meshes/bunny00.off}
zoom=${3:-8}
tool=$build/tools/semireg
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

for cfg in off on; do
  opt="--zoom-lens 0"; [ "$cfg" = on ] && opt="--zoom-lens $zoom"
  # The lens submesh comes from a decompose dump with the lens on (same decomposition).
  "$tool" -q decompose "$mesh" -o "$tmp/base_$cfg.obj" --zoom-lens "$zoom" --dump-dir "$tmp/dump" >/dev/null
  t0=$(date +%s.%N)
  # shellcheck disable=SC2086
  "$tool" -q convert "$mesh" -o "$tmp/$cfg.smr" --levels 6 --errors finest --report "$tmp/$cfg.json" $opt
  t1=$(date +%s.%N)
  echo "$t1 - $t0" | bc > "$tmp/$cfg.wall"
  "$tool" -q levels "$tmp/$cfg.smr" -o "$tmp/levels_$cfg" --limit >/dev/null
done
/usr/bin/python3 - "$tmp" "$tool" "$mesh" <<'PY'
import json, subprocess, sys, glob
import numpy as np
tmp, tool, mesh = sys.argv[1:4]
def read_obj(p):
    v, f = [], []
    for line in open(p):
        if line.startswith('v '): v.append([float(x) for x in line.split()[1:4]])
        elif line.startswith('f '): f.append([int(x.split('/')[0]) - 1 for x in line.split()[1:4]])
    return np.array(v), np.array(f)
lenses = sorted(glob.glob(f"{tmp}/dump/lens_*.obj"))
rows = []
for cfg in ("off", "on"):
    r = json.load(open(f"{tmp}/{cfg}.json"))
    diag = r["input"]["diagonal"] if "diagonal" in r.get("input", {}) else None
    lv = sorted(glob.glob(f"{tmp}/levels_{cfg}/level_*.obj"))
    finest = [p for p in lv if "limit" not in p][-1]
    limit = [p for p in glob.glob(f"{tmp}/levels_{cfg}/*limit*.obj")]
    v, f = read_obj(finest)
    a = 0.5 * np.linalg.norm(np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]]), axis=1)
    med = np.median(a)
    # Finest faces over the lenses: centroid within two mean lens edge lengths of a lens vertex.
    from scipy.spatial import cKDTree
    cen = v[f].mean(axis=1)
    in_lens = np.zeros(len(f), bool)
    for lens in lenses:
        lv, lf = read_obj(lens)
        edge = np.mean(np.linalg.norm(lv[lf[:, 1]] - lv[lf[:, 0]], axis=1))
        d, _ = cKDTree(lv).query(cen)
        in_lens |= d < 2.0 * edge
    lens_max = a[in_lens].max() / med if in_lens.any() else float('nan')
    lens_count = int(in_lens.sum())
    err = []
    for target in [finest] + limit[:1]:
        for lens in lenses:
            c = json.loads(subprocess.run([tool, "-q", "compare", "--json", lens, target],
                                          check=True, capture_output=True, text=True).stdout)
            err.append(c["reference_to_test"])
    fe = r["finest_control_error"]
    base = r["base"]["decompose"]["base"]["num_faces"]
    zl = r["base"]["decompose"]["stages"].get("zoom_lens", {})
    rows.append((cfg, base, a.max() / med, np.percentile(a, 99) / med, err, fe,
                 float(open(f"{tmp}/{cfg}.wall").read()), r["resample"]["guards"]["total"], zl.get("applied"),
                 lens_max, lens_count))
# percent of the input diagonal: the finest error report gives max and max_percent
ref = rows[0][5]["remesh_to_input"]
diag = ref["max"] / ref["max_percent"] * 100.0
print(f"mesh {mesh}; lens faces: " + ", ".join(str(len(read_obj(l)[1])) for l in lenses))
print("| zoom lens | base faces | finest area max/median | p99/median | finest faces over the lens | their largest area/median | lens → finest control mean % | max % | lens → limit mean % | max % | finest control mean → input % | Hausdorff % | guards | wall s |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for cfg, base, amax, a99, err, fe, wall, guards, applied, lens_max, lens_count in rows:
    ec = err[0]; el = err[len(lenses)] if len(err) > len(lenses) else err[0]
    print(f"| {cfg}{' (fell back)' if cfg == 'on' and not applied else ''} | {base} | {amax:.1f} | {a99:.2f} | {lens_count} | {lens_max:.1f} | {100*ec['mean']/diag:.4f} | {100*ec['max']/diag:.3f} | "
          f"{100*el['mean']/diag:.4f} | {100*el['max']/diag:.3f} | {fe['remesh_to_input']['mean_percent']:.4f} | {fe['hausdorff_percent']:.3f} | {guards} | {wall:.2f} |")
PY
