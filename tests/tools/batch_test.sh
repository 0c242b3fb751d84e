#!/usr/bin/env bash
# `semireg batch` end to end (docs/batch.md): 30 small catalog meshes and a broken file with
# --jobs 2 at --levels 3, killed (SIGKILL) midway, then re-run. Checks: the re-run converts only
# what had no stored row and keeps the rest byte for byte; every row matches a single
# `semireg convert` of the same input (counts, errors, identical .smr bytes); the broken input is
# a failed row (exit 3, its message), so is a manifest line naming no file, and the batch exits 4;
# name clashes get _2; a changed input is converted again, an unchanged batch converts nothing.
# Last, --slurm-script-only without a cluster: one array task run by hand, then the merge script
# (4 ok rows, the rest "missing", exit 4).
# Usage: batch_test.sh SEMIREG_BINARY MESH_DIR WORK_DIR
set -u
semireg="${1:?semireg binary}"
meshes="$(cd "${2:?mesh dir}" && pwd)"
work="${3:?work dir}"
rm -rf "$work" && mkdir -p "$work/clash" "$work/single" || exit 1
fail=0
check() {  # check WHAT EXPECTED ACTUAL
  if [ "$2" != "$3" ]; then echo "batch_test: $1: expected '$2', got '$3'" >&2; fail=1; else echo "batch_test: $1: $3"; fi
}
names="3torus P beam blob-closed blob cactus cheese-box corner corner_poly corner_tris_with_hole
  corner_with_hole corner_with_sharp_edge cross cube-meshed cube-ouvert cube-shuffled cube
  cylinder double-torus-3-holes dragknob eight fold geosphere hedra hole icosahedron itemb
  octahedron pipe"
: > "$work/list.txt"
for n in $names; do echo "$meshes/$n.off" >> "$work/list.txt"; done
echo "# a comment line, then a blank one, then a file that is not there" >> "$work/list.txt"
echo >> "$work/list.txt"; echo "missing.off" >> "$work/list.txt"
cp "$meshes/cube-shuffled.off" "$work/clash/cube.off"  # 30th mesh, same stem as cube.off
printf 'OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 9\n' > "$work/clash/broken.off"
out="$work/out"
args=(batch "$work/list.txt" "$work/clash" -o "$out" --jobs 2 --levels 3)

# 1. Start, kill the whole batch (SIGKILL: no cleanup of its own) once a third of the rows exist.
"$semireg" -q "${args[@]}" > "$work/run1.log" 2>&1 &
pid=$!
for _ in $(seq 600); do
  [ "$(ls "$out/batch/rows" 2>/dev/null | wc -l)" -ge 10 ] && break
  sleep 0.1
done
kill -KILL "$pid"; wait "$pid" 2>/dev/null
sleep 1  # the workers get SIGTERM from the kernel (PR_SET_PDEATHSIG) and remove their temporaries
check "no worker left after the kill" "0" "$(pgrep -f -- "-o $out/" | wc -l)"
check "no temporaries left after the kill" "0" "$(find "$out" -name '*semireg-tmp*' | wc -l)"
stored=$(grep -l '"status": "ok"' "$out"/batch/rows/*.json | wc -l)
[ "$stored" -ge 5 ] && [ "$stored" -lt 30 ] || { echo "batch_test: killed with $stored rows stored: not midway" >&2; fail=1; }
before=$(cd "$out" && md5sum *.smr | sort)

# 2. Re-run: only the missing ones are converted; exit 4 because of the broken input.
"$semireg" -q "${args[@]}" > "$work/run2.log" 2>&1
check "exit code with a failed row" 4 $?
python3 - "$out/summary.json" "$stored" <<'PY' || fail=1
import json, sys
s = json.load(open(sys.argv[1])); stored = int(sys.argv[2]); rows = s["rows"]
ok = [r for r in rows if r["status"] == "ok"]
bad = {r["name"]: r for r in rows if r["status"] != "ok"}
kept = [r for r in rows if r["run"] == "kept"]
errors = []
if len(rows) != 32: errors.append(f"{len(rows)} rows, not 32")
if len(ok) != 30: errors.append(f"{len(ok)} ok rows, not 30: {sorted(bad)}")
if sorted(bad) != ["broken", "missing"] or bad["broken"]["exit_code"] != 3 or "broken.off" not in bad["broken"]["message"]:
    errors.append(f"the failed rows: {bad}")
elif "does not exist" not in bad["missing"]["message"] or "list.txt line 32" not in bad["missing"]["message"]:
    errors.append(f"the missing manifest line: {bad['missing']}")
if len(kept) != stored: errors.append(f"{len(kept)} rows kept, {stored} were stored before the re-run")
if not any(r["name"] == "cube_2" and r["input"].endswith("clash/cube.off") for r in rows):
    errors.append("the clash: no cube_2 for clash/cube.off")
print(f"batch_test: re-run: {len(rows)} rows, {len(ok)} ok, {len(kept)} kept, {len(rows) - len(kept)} converted")
if errors: print("batch_test: " + "; ".join(errors), file=sys.stderr); sys.exit(1)
PY
after=$(cd "$out" && md5sum *.smr | sort)
check "kept outputs unchanged" "" "$(comm -23 <(echo "$before") <(echo "$after"))"

# 3. Rows against single conversions of the same inputs.
python3 - "$out/summary.json" > "$work/pairs.txt" <<'PY'
import json, sys
for r in json.load(open(sys.argv[1]))["rows"]:
    if r["status"] == "ok": print(r["name"], r["input"])
PY
while read -r name input; do
  "$semireg" -q --threads 1 convert "$input" -o "$work/single/$name.smr" --report "$work/single/$name.report.json" --levels 3 \
    > /dev/null 2>&1 || { echo "batch_test: single convert of $input failed" >&2; fail=1; }
  cmp -s "$out/$name.smr" "$work/single/$name.smr" || { echo "batch_test: $name.smr differs from a single convert" >&2; fail=1; }
done < "$work/pairs.txt"
python3 - "$out/summary.json" "$work/single" <<'PY' || fail=1
import json, sys
errors = 0
for r in json.load(open(sys.argv[1]))["rows"]:
    if r["status"] != "ok": continue
    j = json.load(open(f"{sys.argv[2]}/{r['name']}.report.json"))
    e = j["levels"][-1]["limit_error"]
    want = (j["input"]["faces"], j["base"]["faces"], j["num_levels"], e["remesh_to_input"]["rms_percent"], e["hausdorff_percent"])
    got = (r["faces"], r["base_faces"], r["levels"], r["rms_error_percent"], r["hausdorff_percent"])
    if want != got: print(f"batch_test: {r['name']}: row {got}, single convert {want}", file=sys.stderr); errors += 1
print(f"batch_test: rows against single conversions: {errors} differ")
sys.exit(1 if errors else 0)
PY

# 4. Nothing changed: nothing converted. A changed input: that one converted again.
"$semireg" -q "${args[@]}" > /dev/null 2>&1
check "third run: converted" 2 "$(grep -c '"run": "converted"' "$out/summary.json")"  # broken, missing
printf '\n' >> "$work/clash/cube.off"  # same mesh, other bytes: other hash
"$semireg" -q "${args[@]}" > /dev/null 2>&1
check "after changing clash/cube.off: converted" 3 "$(grep -c '"run": "converted"' "$out/summary.json")"
check "csv rows" 33 "$(wc -l < "$out/summary.csv")"

# 5. --slurm-script-only without a cluster: the scripts, one task run by hand, then the merge.
"$semireg" -q batch "$work/list.txt" -o "$work/sl" --slurm --slurm-script-only --per-task 4 --levels 3 > "$work/sl.txt" 2>&1
check "script-only exit code" 0 $?
check "array range" "#SBATCH --array=0-7" "$(grep -- '--array' "$work/sl/batch/slurm/array.sbatch")"
check "nothing submitted" 1 "$(grep -c '^submit with: ' "$work/sl.txt")"
SLURM_ARRAY_TASK_ID=1 bash "$work/sl/batch/slurm/array.sbatch" > /dev/null 2>&1
check "task 1 exit code" 0 $?
bash "$work/sl/batch/slurm/merge.sbatch" > /dev/null 2>&1
check "merge exit code (rows missing)" 4 $?
check "merged: ok rows (task 1 = inputs 4-7)" 4 "$(grep -c '"status": "ok"' "$work/sl/summary.json")"
check "merged: missing rows (30 inputs: the list alone)" 26 "$(grep -c '"status": "missing"' "$work/sl/summary.json")"
check "merged: failed rows (no task ran the missing line)" 0 "$(grep -c '"status": "failed"' "$work/sl/summary.json")"
exit $fail
