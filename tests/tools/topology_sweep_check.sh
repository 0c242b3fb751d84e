#!/usr/bin/env bash
# docs/any_topology.md §7 as a test: bench/topology_sweep.sh (decompose + convert on every file in
# data/meshes, each under `timeout 60`), then the outcome counts the doc states: of the 154 files,
# 135 convert, the 7 named ones stop with a clean exit 4, the 12 point clouds with exit 3; no
# timeout, no crash, no other exit code, and every decompose base keeps the input's topology
# (pig.stl excepted: its written OBJ welds split vertices again, see the doc).
# Usage: topology_sweep_check.sh BUILD_DIR [TABLE.md]
#   SWEEP_TABLE=T.md checks an existing table instead of running the sweep (e.g. the doc's).
set -u
here="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:?build dir}"
table="${2:-$(mktemp)}"
if [ -n "${SWEEP_TABLE:-}" ]; then
  table="$SWEEP_TABLE"
else
  bash "$here/bench/topology_sweep.sh" "$build" "$table" || { echo "sweep: the script failed" >&2; exit 1; }
fi
rows() { grep -E '^\| [^|]+\.(off|obj|ply|stl) \|' "$table"; }
col() { awk -F'|' -v c="$1" '{ gsub(/^ +| +$/, "", $2); gsub(/^ +| +$/, "", $c); print $2 "\t" $c }'; }
fail=0
check() {  # check WHAT EXPECTED ACTUAL
  if [ "$2" != "$3" ]; then echo "sweep: $1: expected $2, got $3" >&2; fail=1; else echo "sweep: $1: $3"; fi
}
check "files" 154 "$(rows | wc -l)"
check "convert ok" 135 "$(rows | col 11 | awk -F'\t' '$2 == "ok"' | wc -l)"
check "convert exit 3 (no faces)" 12 "$(rows | col 11 | awk -F'\t' '$2 ~ /^exit 3: .*no faces/' | wc -l)"
exit4="$(rows | col 11 | awk -F'\t' '$2 ~ /^exit 4: /{print $1}' | sort | tr '\n' ' ')"
check "convert exit 4" "blade.off boeing.off bones.off cheese.off ChineseDragon-10kv.off polygon_mesh.off turbine.off " \
  "$(echo "$exit4" | tr ' ' '\n' | grep . | sort -f | tr '\n' ' ')"
other="$(rows | col 11 | awk -F'\t' '$2 != "ok" && $2 !~ /^exit [34]: /{print $1 ": " $2}')"
check "other outcomes (timeout, crash, exit 1/2)" "" "$other"
lost="$(rows | col 9 | awk -F'\t' '$2 == "NO" && $1 != "pig.stl" {print $1}' | tr '\n' ' ')"
check "decompose bases that lose the topology" "" "$lost"
exit $fail
