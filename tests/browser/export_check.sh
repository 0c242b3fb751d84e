#!/usr/bin/env bash
# The `semireg export` .usda read by TinyUSDZ in headless Chromium (docs/export.md): convert a
# catalog mesh, export every level as variants and one level alone, and check what TinyUSDZ read
# against the level meshes `semireg levels` writes (counted here from the OBJ text). With
# CREASED_MESH, also a hierarchy with crease tags (--domain simplify --tag-base-creases 40): the
# crease and corner arrays TinyUSDZ read against the `t crease` / `t corner` lines of the levels.
# usage: export_check.sh SEMIREG NODE_MODULES MESH [CREASED_MESH]
set -euo pipefail
semireg=$1 modules=$2 mesh=$3 creased=${4:-}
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

[ -n "$creased" ] || exit 0
"$semireg" convert "$creased" -o "$work/c.smr" --levels 3 --domain simplify --tag-base-creases 40 \
  --no-warnings 2>/dev/null
"$semireg" levels "$work/c.smr" -o "$work/clv" 2>/dev/null
"$semireg" export "$work/c.smr" -o "$work/c1.usda" --level 1 2>/dev/null
"$semireg" export "$work/c.smr" -o "$work/call.usda" --all-levels 2>/dev/null
tags() {  # the expected crease fields of level $1
  local n k
  n=$(grep -c "^t crease " "$work/clv/level_$1.obj") k=$(grep -c "^t corner " "$work/clv/level_$1.obj")
  [ "$n" -gt 0 ] || { echo "export_check: level $1 of $creased has no crease tags" >&2; exit 1; }
  echo "\"creaseIndices\":$((2 * n)),\"creaseLengths\":$n,\"creaseLengthValues\":[2],\
\"creaseSharpnesses\":[10],\"cornerIndices\":$k,\"cornerSharpnesses\":$([ "$k" -gt 0 ] && echo '[10]' || echo '[]')"
}
node "$here/usd_check.mjs" "$modules" "$work/c1.usda" --expect "{$common,$(tags 1),\
\"points\":$(count v "$work/clv/level_1.obj"),\"faces\":$(count f "$work/clv/level_1.obj")}"
# --all-levels: the first arrays in the file are level 0's.
node "$here/usd_check.mjs" "$modules" "$work/call.usda" --expect "{$common,$(tags 0),\
\"variantSelection\":\"level_2\"}"
