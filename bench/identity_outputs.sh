#!/usr/bin/env bash
# Outputs for a behaviour-identity check (issue 14: refactors keep bases and hierarchies
# byte-identical): `semireg decompose` (base .obj) and `semireg convert` (.smr, default
# decomposition base, and --domain simplify) of a handful of catalog meshes, plus
# `semireg info` of a PLY and an OBJ, into OUT_DIR. Run it with the build before and after a
# change, then compare: cmp every file (diff -r OUT_BEFORE OUT_AFTER).
#   bench/identity_outputs.sh BUILD_DIR OUT_DIR [mesh...]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${1:?build dir}
out=${2:?output dir}
shift 2
meshes=("$@")
[ ${#meshes[@]} -eq 0 ] && meshes=(mushroom.off cactus.off fandisk.off eight.off cube-ouvert.off
  colored_tetra.ply head.off knot2.off)
tool=$build/tools/semireg
mkdir -p "$out"
for m in "${meshes[@]}"; do
  n=${m%.*}
  # Exit codes are part of the behaviour: recorded, not fatal.
  set +e
  timeout 600 nice "$tool" -q decompose "$here/data/meshes/$m" -o "$out/$n.base.obj" \
    >"$out/$n.decompose.out" 2>&1
  echo "decompose rc=$?" >>"$out/$n.rc"
  timeout 600 nice "$tool" -q convert "$here/data/meshes/$m" -o "$out/$n.smr" --levels 3 \
    >"$out/$n.convert.out" 2>&1
  echo "convert rc=$?" >>"$out/$n.rc"
  timeout 600 nice "$tool" -q convert "$here/data/meshes/$m" -o "$out/$n.simplify.smr" --levels 3 \
    --domain simplify >"$out/$n.convert_simplify.out" 2>&1
  echo "convert simplify rc=$?" >>"$out/$n.rc"
  set -e
done
# The paths through p^-1 and the decomposition of a simplified copy, on mushroom and knot1.
set +e
for m in mushroom.off knot1.off; do
  n=${m%.*}
  timeout 600 nice "$tool" -q convert "$here/data/meshes/$m" -o "$out/$n.param.smr" --levels 3 \
    --resample param >"$out/$n.convert_param.out" 2>&1
  echo "convert param rc=$?" >>"$out/$n.rc"
  timeout 600 nice "$tool" -q decompose "$here/data/meshes/$m" -o "$out/$n.copy.base.obj" \
    --decompose-faces 2000 >"$out/$n.decompose_copy.out" 2>&1
  echo "decompose copy rc=$?" >>"$out/$n.rc"
  timeout 600 nice "$tool" -q convert "$here/data/meshes/$m" -o "$out/$n.copy_param.smr" --levels 3 \
    --resample param --decompose-faces 2000 >"$out/$n.convert_copy_param.out" 2>&1
  echo "convert copy param rc=$?" >>"$out/$n.rc"
done
set -e
for m in colored_tetra.ply b9.ply; do
  "$tool" info "$here/data/meshes/$m" --json >"$out/${m%.*}.info.json" 2>&1 || true
done
# Timings differ run to run: the reports are not written, only the geometry and the messages.
ls "$out" | wc -l
