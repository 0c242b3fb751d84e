#!/bin/bash
# Usage: bench/finest_guide.sh OUTDIR "MESH..." [convert options...]: converts each mesh of
# data/meshes (default L = 5, --report) into OUTDIR/MESH.{smr,json} and prints one line per mesh
# from the report: the finest control mesh's folds > 120 deg, zero-area faces, coincident
# vertices, self-intersecting pairs, the finest limit RMS and control mean (% of the diagonal),
# the last pass's guards / off-sheet / guided counts and the convert's wall time.
# bench/finest_guide.py BEFORE AFTER makes the before/after table from two such directories.
out=$1
meshes=$2
shift 2
S=${SEMIREG:-build/tools/semireg}
mkdir -p "$out"
for m in $meshes; do
  start=$(date +%s.%N)
  if ! timeout 1200 nice "$S" -q convert "data/meshes/$m.off" -o "$out/$m.smr" --report "$out/$m.json" \
    "$@" 2>"$out/$m.err"; then
    echo "$m: convert failed ($(tail -1 "$out/$m.err"))"
    continue
  fi
  end=$(date +%s.%N)
  python3 - "$out/$m.json" "$m" "$(echo "$end - $start" | bc)" <<'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
q = j["levels"][-1]["control_quality"]
lim = j["levels"][-1]["limit_error"]["input_to_remesh"]["rms_percent"]
fc = (j.get("finest_control_error") or {}).get("remesh_to_input", {}).get("mean_percent", float("nan"))
r = j["resample"]
print(f"{sys.argv[2]}: folds>120 {q['folds']['over_120']} zero-area {q['zero_area_faces']} "
      f"coincident {q['coincident_vertices']} self-int {q['self_intersecting_pairs']} "
      f"finest limit RMS {lim:.4f} % ctrl mean {fc:.5f} % guards {r['guards']['total']} "
      f"off-sheet {r['guards'].get('off_sheet', 0)} guided {r.get('guided', {}).get('samples', 0)} "
      f"wall {float(sys.argv[3]):.1f} s")
EOF
done
