#!/bin/sh
# Decomposition benchmark (issue 3): per-stage times of `semireg decompose` on bunny00.off at the
# defaults (median of N runs, no dumps), and the epsilon table (base faces for epsilon from coarse
# to fine on three meshes, checked for monotonicity).
# Usage: bench/decompose_bench.sh [--check] [BUILD_DIR] [RUNS]   (default build, 3 runs)
#   --check: exit 1 if the epsilon table is not monotone (docs/decomposition.md: a larger epsilon
#   never gives more base faces) or a decomposition in it fails.
set -eu
check=0
if [ "${1:-}" = "--check" ]; then check=1; shift; fi
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build}
runs=${2:-3}
tool=$build/tools/semireg
meshes=$here/data/meshes
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

echo "== bunny00.off stage times, median of $runs (seconds)"
python3 - "$tmp" "$runs" "$tool" "$meshes/bunny00.off" <<'PY'
import json, statistics, subprocess, sys, time
tmp, runs, tool, mesh = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
walls = []
for i in range(runs):  # wall time of the whole command: process start, read, decompose, write
    t = time.perf_counter()
    subprocess.run([tool, "-q", "decompose", mesh, "-o", f"{tmp}/b.obj", "--report", f"{tmp}/r{i}.json"], check=True)
    walls.append(time.perf_counter() - t)
reps = [json.load(open(f"{tmp}/r{i}.json")) for i in range(runs)]
stages = list(reps[0]["stages"].keys())
for s in stages:
    print(f"{s:16s} {statistics.median(r['stages'][s]['seconds'] for r in reps):.3f}")
print(f"{'decompose':16s} {statistics.median(r['seconds'] for r in reps):.3f}")
print(f"{'tool (w/ load)':16s} {statistics.median(r['tool_seconds'] for r in reps):.3f}")
print(f"{'command wall':16s} {statistics.median(walls):.3f}  (runs: {' '.join(f'{w:.2f}' for w in walls)})")
print(f"base faces       {reps[0]['base']['num_faces']}")
PY

echo "== epsilon table (base faces; '-' = ProcessingError)"
eps="6 4 3 2 1.5 1 0.75 0.5"
printf "%-14s" mesh; for e in $eps; do printf " %6s" "$e%"; done; echo
misses=0
for m in mushroom.off bunny00.off fandisk.off; do
  printf "%-14s" "$m"
  prev=0
  for e in $eps; do
    if "$tool" -q decompose "$meshes/$m" -o "$tmp/e.obj" --epsilon "$e" --report "$tmp/e.json" 2>/dev/null; then
      f=$(python3 -c "import json;print(json.load(open('$tmp/e.json'))['base']['num_faces'])")
      mark=""; [ "$prev" -gt 0 ] && [ "$f" -lt "$prev" ] && mark="!" && misses=$((misses + 1))
      printf " %6s" "$f$mark"; prev=$f
    else
      printf " %6s" "-"; misses=$((misses + 1))
    fi
    rm -f "$tmp/e.json"
  done
  echo
done
echo "('!' marks a finer epsilon giving fewer faces than the coarser one before it: not monotone)"
if [ "$check" = 1 ]; then
  if [ "$misses" -gt 0 ]; then echo "check: $misses entries not monotone or failed" >&2; exit 1; fi
  echo "check: the epsilon table is monotone on all three meshes"
fi
