#!/bin/bash
# Usage: finest_sweep.sh OUTDIR [convert options...]: convert six catalog meshes at L = 5, write the
# finest control mesh and print `semireg info` of it (folds, zero-area, coincident, self-intersections).
out=$1; shift
S=${SEMIREG:-build/tools/semireg}
mkdir -p "$out"
for m in bunny00 fandisk mushroom elephant cow femur; do
  /usr/bin/time -f "$m convert %e s %M KB" timeout 600 nice $S -q convert data/meshes/$m.off -o $out/$m.smr --report $out/$m.json "$@" 2>>$out/time.txt
  timeout 300 $S -q levels $out/$m.smr -o $out/$m --level 4 >/dev/null 2>&1
  echo "== $m"; timeout 300 $S info $out/$m/level_4.obj 2>&1
done
