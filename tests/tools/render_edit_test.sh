#!/usr/bin/env bash
# docs/editing.md's pictures pipeline on the mushroom (bench/move_cage.py, bench/render_mesh.py):
# the moved cage keeps every face line and changes exactly the printed vertices by the offset,
# `semireg edit --replace-level 0` accepts it, and the before/after picture has the asked size,
# a shaded surface in each panel and panels that differ. Exit 77 (skip) without numpy.
#   render_edit_test.sh SEMIREG MESH_DIR WORK_DIR
set -euo pipefail
semireg=$(realpath "$1") meshes=$(realpath "$2") work=$3
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
py=/usr/bin/python3
$py -c "import numpy" 2>/dev/null || { echo "no numpy for $py: skipped"; exit 77; }
rm -rf "$work" && mkdir -p "$work" && cd "$work"
"$semireg" convert "$meshes/mushroom.off" -o m.smr --levels 3 2>/dev/null
"$semireg" levels m.smr -o cage --level 0 --format obj 2>/dev/null
moved=$($py "$here/bench/move_cage.py" cage/level_0.obj moved.obj --zmin 0.05 --rmax 10 --by 0,0,0.2)
$py - cage/level_0.obj moved.obj "$moved" <<'PY'
import sys
a, b = (open(p).read().splitlines() for p in sys.argv[1:3])
moved = {int(k) for k in sys.argv[3].split(",")}
assert [l for l in a if not l.startswith("v ")] == [l for l in b if not l.startswith("v ")], "non-vertex lines changed"
va = [[float(x) for x in l.split()[1:]] for l in a if l.startswith("v ")]
vb = [[float(x) for x in l.split()[1:]] for l in b if l.startswith("v ")]
assert len(va) == len(vb) and 0 < len(moved) < len(va)
for k, (p, q) in enumerate(zip(va, vb)):
    d = [q[i] - p[i] for i in range(3)]
    want = [0, 0, 0.2] if k in moved else [0, 0, 0]
    assert max(abs(d[i] - want[i]) for i in range(3)) < 1e-12, f"vertex {k}: {d}"
    assert (k in moved) == (p[2] > 0.05), f"vertex {k} z {p[2]} selection"
PY
"$semireg" edit m.smr -o e.smr --replace-level 0 moved.obj 2>/dev/null
"$semireg" levels m.smr -o before --limit 2>/dev/null
"$semireg" levels e.smr -o after --limit 2>/dev/null
$py "$here/bench/render_mesh.py" pic.png before/limit.obj:cage/level_0.obj after/limit.obj:moved.obj \
  --mark "$moved" --size 400x200
$py - pic.png <<'PY'
import struct, sys, zlib
import numpy as np
data = open(sys.argv[1], "rb").read()
assert data[:8] == b"\x89PNG\r\n\x1a\n"
w, h = struct.unpack(">II", data[16:24])
assert (w, h) == (400, 200), (w, h)
i, idat = 8, b""
while i < len(data):
    n, t = struct.unpack(">I4s", data[i:i + 8])
    idat += data[i + 8:i + 8 + n] if t == b"IDAT" else b""
    i += 12 + n
img = np.frombuffer(zlib.decompress(idat), np.uint8).reshape(h, 1 + 3 * w)[:, 1:].reshape(h, w, 3).astype(int)
left, right = img[:, :200], img[:, 200:]
for name, p in (("before", left), ("after", right)):
    cover = (p.sum(axis=2) < 3 * 250).mean()
    red = ((p[..., 0] > 180) & (p[..., 1] < 60)).sum()
    assert 0.1 < cover < 0.9, f"{name}: {cover:.2f} of the panel covered"
    assert red > 0, f"{name}: no marked vertex drawn"
changed = (np.abs(left - right).sum(axis=2) > 30).mean()
assert changed > 0.05, f"before and after differ in only {changed:.3f} of the pixels"
print(f"ok: covered, marked, {changed:.2f} of the pixels differ")
PY
