#!/usr/bin/env bash
# Issue 5 sweep: `semireg decompose` and `semireg convert` (default --domain decompose) on EVERY
# mesh in data/meshes, each under `timeout 60`. Prints a markdown table: mesh, input topology
# (faces, components, genus, boundary loops), decompose outcome (ok / exit code + message), base
# faces, whether the base keeps chi / loops / components, decompose time, convert outcome + time,
# and the decompose base's smallest 3D angle before -> after the base shaping (issue 12), with the
# distribution of the smallest angles over all meshes after the table.
#
# Usage: bench/topology_sweep.sh [BUILD_DIR] [OUT.md] [-- extra decompose/convert options]
#   SWEEP_CONVERT=0 skips convert; SWEEP_MESHES="a.off b.off" restricts the set; SWEEP_TIMEOUT=60;
#   SWEEP_TOOL=path runs that semireg binary instead of BUILD_DIR/tools/semireg (e.g. a snapshot
#   copy with its libraries on LD_LIBRARY_PATH, so a rebuild does not change a running sweep).
set -u
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
out="${2:-/dev/stdout}"
shift $(( $# >= 2 ? 2 : $# ))
[ "${1:-}" = "--" ] && shift
extra=("$@")
tool="${SWEEP_TOOL:-$build/tools/semireg}"
limit="${SWEEP_TIMEOUT:-60}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
meshes="${SWEEP_MESHES:-$(cd "$here/data/meshes" && ls)}"

field() {  # field NAME FILE -> value of "NAME   value" from `semireg info`
  awk -v k="$1" '$0 ~ "^"k" " { sub("^"k" +", ""); print; exit }' "$2"
}
first_error() {  # the tool's error line, shortened for a table cell
  { grep -m1 "^semireg: error" "$1" || grep -m1 -i "error" "$1"; } | sed -e 's/^semireg: error: //' -e 's/|/\//g' | cut -c1-150
}

{
echo "| mesh | faces | comp. | genus | loops | decompose | base faces | topology kept | decompose s | convert | convert s | base min angle ° (shaping before → after) |"
echo "|---|---|---|---|---|---|---|---|---|---|---|---|"
for name in $meshes; do
  mesh="$here/data/meshes/$name"
  [ -f "$mesh" ] || continue
  "$tool" info "$mesh" > "$work/info.txt" 2> "$work/info.err"
  faces="$(field faces "$work/info.txt")"; comps="$(field components "$work/info.txt")"; comps="${comps%% *}"
  genus="$(field genus "$work/info.txt")"; loops="$(field 'boundary loops' "$work/info.txt")"
  chi="$(field 'euler characteristic' "$work/info.txt")"
  rm -f "$work/base.obj" "$work/report.json"
  t0=$(date +%s.%N)
  timeout "$limit" "$tool" decompose "$mesh" -o "$work/base.obj" --report "$work/report.json" \
    "${extra[@]}" > /dev/null 2> "$work/dec.err"
  rc=$?
  t1=$(date +%s.%N)
  dsec=$(printf "%.2f" "$(echo "$t1 - $t0" | bc)")
  base="-"; kept="-"; angle="-"
  if [ $rc -eq 0 ]; then
    outcome="ok"
    angle="$(python3 -c 'import json,sys; s=json.load(open(sys.argv[1]))["stages"].get("base_shape", {}); print("%.1f → %.1f" % (s["min_angle_before"], s["min_angle_after"]))' "$work/report.json" 2>/dev/null || echo "-")"
    [ "$angle" != "-" ] && echo "$angle" | cut -d" " -f3 >> "$work/angles.txt"
    "$tool" info "$work/base.obj" > "$work/binfo.txt" 2>/dev/null
    base="$(field faces "$work/binfo.txt")"
    if [ "$(field components "$work/binfo.txt")" = "$comps" ] &&
       [ "$(field 'euler characteristic' "$work/binfo.txt")" = "$chi" ] &&
       [ "$(field 'boundary loops' "$work/binfo.txt")" = "$loops" ]; then kept="yes"; else kept="NO"; fi
  elif [ $rc -eq 124 ]; then
    outcome="timeout (${limit} s)"
  else
    outcome="exit $rc: $(first_error "$work/dec.err")"
  fi
  conv="-"; csec="-"
  if [ "${SWEEP_CONVERT:-1}" = "1" ]; then
    t0=$(date +%s.%N)
    timeout "$limit" "$tool" convert "$mesh" -o "$work/out.smr" "${extra[@]}" > /dev/null 2> "$work/conv.err"
    crc=$?
    t1=$(date +%s.%N)
    csec=$(printf "%.2f" "$(echo "$t1 - $t0" | bc)")
    if [ $crc -eq 0 ]; then conv="ok"; elif [ $crc -eq 124 ]; then conv="timeout (${limit} s)";
    else conv="exit $crc: $(first_error "$work/conv.err")"; fi
  fi
  [ -z "$faces" ] && faces="-" && comps="-" && genus="-" && loops="-"
  echo "| $name | $faces | $comps | $genus | $loops | $outcome | $base | $kept | $dsec | $conv | $csec | $angle |"
done
if [ -s "$work/angles.txt" ]; then
  echo
  echo "Smallest base angle after shaping, over the $(wc -l < "$work/angles.txt") decomposed meshes:"
  awk '{ a = $1 + 0; b = a < 2 ? "< 2" : a < 5 ? "2-5" : a < 10 ? "5-10" : a < 15 ? "10-15" : a < 20 ? "15-20" : ">= 20"; n[b]++ }
       END { split("< 2,2-5,5-10,10-15,15-20,>= 20", k, ","); s = ""; for (i = 1; i <= 6; i++) s = s k[i] " deg: " (n[k[i]] + 0) (i < 6 ? ", " : ""); print s }' "$work/angles.txt"
fi
} > "$out"
