#!/usr/bin/env bash
# The `semireg export` .usda read by TinyUSDZ in headless Chromium (docs/export.md): convert a
# catalog mesh, export every level as variants and one level alone, and check what TinyUSDZ read
# against the level meshes `semireg levels` writes (counted here from the OBJ text).
# usage: export_check.sh SEMIREG NODE_MODULES MESH
set -euo pipefail
semireg=$1 modules=$2 mesh=$3
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$semireg" convert "$mesh" -o "$work/h.smr" --levels 3 --no-warnings 2>/dev/null
"$semireg" levels "$work/h.smr" -o "$work/lv" 2>/dev/null
"$semireg" export "$work/h.smr" -o "$work/all.usda" --all-levels 2>/dev/null
"$semireg" export "$work/h.smr" -o "$work/one.usda" --level 1 --up-axis Z --meters-per-unit 0.01 2>/dev/null

count() { grep -c "^$1 " "$2"; }
variants="" sep=""
for j in 0 1 2; do
  variants+="$sep\"level_$j\":$(count v "$work/lv/level_$j.obj")" sep=","
done
common='"defaultPrim":"mesh","subdivisionScheme":"loop","interpolateBoundary":"edgeAndCorner","orientation":"rightHanded","meshes":1'
node "$here/usd_check.mjs" "$modules" "$work/all.usda" --expect "{$common,\"upAxis\":\"Y\",\
\"metersPerUnit\":1,\"variantSelection\":\"level_2\",\"variants\":{$variants},\
\"points\":$(count v "$work/lv/level_2.obj"),\"faces\":$(count f "$work/lv/level_2.obj")}"
node "$here/usd_check.mjs" "$modules" "$work/one.usda" --expect "{$common,\"upAxis\":\"Z\",\
\"metersPerUnit\":0.01,\"variantSelection\":null,\"variants\":{},\
\"points\":$(count v "$work/lv/level_1.obj"),\"faces\":$(count f "$work/lv/level_1.obj")}"
