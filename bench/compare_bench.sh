#!/usr/bin/env bash
# Times `semireg compare bunny00.off bunny00.off` (the issue's target: under 5 s on 2 cores).
# Prints each run's wall time, user+sys CPU time and the compare stage's own time, then the
# medians of RUNS runs (default 5). Exit 1 if the median wall time is 5 s or more.
# usage: bench/compare_bench.sh [BUILD_DIR] [RUNS]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$here/build}"
runs="${2:-5}"
exe="$build/tools/semireg"
mesh="$here/data/meshes/bunny00.off"
[[ -x "$exe" ]] || { echo "no $exe: build first" >&2; exit 2; }
[[ -f "$mesh" ]] || { echo "no $mesh: run scripts/setup.sh" >&2; exit 2; }
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
walls=(); cpus=(); stages=()
for ((i = 1; i <= runs; ++i)); do
  /usr/bin/time -f "%e %U %S" -o "$tmp/time" "$exe" -q compare "$mesh" "$mesh" --json >"$tmp/out.json"
  read -r wall user sys <"$tmp/time"
  stage=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["seconds"])' "$tmp/out.json")
  cpu=$(python3 -c "print(round($user + $sys, 2))")
  echo "run $i: wall $wall s, cpu $cpu s, compare stage $(printf %.2f "$stage") s"
  walls+=("$wall"); cpus+=("$cpu"); stages+=("$stage")
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
mw=$(median "${walls[@]}"); mc=$(median "${cpus[@]}"); ms=$(median "${stages[@]}")
echo; echo "median of $runs: wall $mw s, cpu $mc s, compare stage $(printf %.2f "$ms") s (load: $(cut -d' ' -f1-3 /proc/loadavg))"
awk -v w="$mw" 'BEGIN { exit !(w < 5.0) }' || { echo "median wall time $mw s is not under 5 s" >&2; exit 1; }
