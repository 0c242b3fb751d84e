#!/usr/bin/env bash
# The HTML report of `semireg convert --html` in headless Chromium (docs/report.md): convert each
# mesh with --report and --html, `semireg report` the first one again from its files, and make
# the page of a failed conversion (exit 4); then check every page against its JSON report in one
# browser (report_check.mjs). Pages and screenshots of each section stay in OUT_DIR.
# usage: report_check.sh SEMIREG NODE_MODULES OUT_DIR MESH...
set -euo pipefail
semireg=$1 modules=$2 out=$3
shift 3
here=$(cd "$(dirname "$0")" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
start=$(date +%s%N)
pages=()
for mesh in "$@"; do
  name=$(basename "${mesh%.*}")
  "$semireg" -q --no-warnings convert "$mesh" -o "$work/$name.smr" --report "$work/$name.json" \
    --html "$out/$name.html" --dump-dir "$work/$name.dump"
  echo "$name: $(stat -c %s "$out/$name.html") bytes"
  pages+=("$out/$name.html" "$work/$name.json" "$name")
done
# `semireg report` after the fact, from the first mesh's .smr, JSON report and dump folder: the
# same checks (the error colours come from the input named in the .smr's provenance).
first=$(basename "${1%.*}")
"$semireg" -q report "$work/$first.smr" --json "$work/$first.json" --dump-dir "$work/$first.dump" \
  -o "$out/${first}_report_command.html"
pages+=("$out/${first}_report_command.html" "$work/$first.json" "${first}_report_command")
# A conversion that fails: the last mesh (fandisk in CTest) from an 8-pixel shape image, whose
# curves cross and cannot be refined: exit 4, and the page still shows the run up to the failure
# and the reason.
last=${*: -1}
rc=0
"$semireg" -q --no-warnings convert "$last" -o "$work/failed.smr" --image-size 8 --levels 2 \
  --html "$out/failed.html" 2>"$work/failed.err" || rc=$?
if [ "$rc" -ne 4 ]; then
  echo "FAIL the failing conversion exited $rc, not 4: $(cat "$work/failed.err")" >&2
  exit 1
fi
[ ! -e "$work/failed.smr" ] || { echo "FAIL a failed conversion left its .smr" >&2; exit 1; }
pages+=("$out/failed.html" - failed)
echo "report check: pages written in $(( ($(date +%s%N) - start) / 1000000 )) ms"
node "$here/report_check.mjs" "$modules" "$out" "${pages[@]}"
echo "report check: $(( ($(date +%s%N) - start) / 1000000 )) ms"
