#!/usr/bin/env bash
# The lint habit (issue 14 item 7): clang-tidy with the checked-in .clang-tidy (naming,
# bugprone-*, performance-*; warnings are errors) on the project's own C++ files, through the
# compile_commands.json of a build (CMAKE_EXPORT_COMPILE_COMMANDS is on).
#   scripts/check_tidy.sh [BUILD_DIR]          the .cpp files changed since the merge base with
#                                              SEMIREG_TIDY_BASE (default: main; on main itself
#                                              the last commit's), plus the .cpp files that
#                                              include a changed header by name
#   scripts/check_tidy.sh --all [BUILD_DIR]    every project .cpp in the compilation database
# A whole-tree run is ~130 translation units, several of them CGAL-heavy: 25-40 min of CPU, too
# long for CI's 2 cores next to the test suite, so scripts/test.sh runs the changed files (the
# default; a few files take 1-3 min). Files run in parallel (run-clang-tidy, one job per core).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
all=0
if [ "${1:-}" = "--all" ]; then all=1; shift; fi
build=${1:-$here/build}
db="$build/compile_commands.json"
[ -f "$db" ] || { echo "check_tidy: no $db (configure the build first)" >&2; exit 1; }
runner=$(command -v run-clang-tidy || command -v run-clang-tidy-14 || true)
command -v clang-tidy >/dev/null 2>&1 && [ -n "$runner" ] ||
  { echo "check_tidy: clang-tidy / run-clang-tidy not found (setup.sh installs clang-tidy)" >&2; exit 1; }
cd "$here"

# The project's translation units in the database (no generated files, no third-party code).
mapfile -t units < <(python3 - "$db" "$here" <<'PY'
import json, os, sys
db, root = sys.argv[1], os.path.realpath(sys.argv[2])
seen = set()
for e in json.load(open(db)):
    f = os.path.realpath(os.path.join(e["directory"], e["file"]))
    rel = os.path.relpath(f, root)
    if rel.split(os.sep)[0] in ("libdomain", "libmultires", "tools", "tests", "fuzz") and rel not in seen:
        seen.add(rel)
        print(rel)
PY
)
if [ "$all" = 0 ]; then
  base=$(git merge-base HEAD "${SEMIREG_TIDY_BASE:-main}" 2>/dev/null || true)
  # On the base branch itself (CI on main): the files of the last commit.
  if [ -n "$base" ] && [ "$base" = "$(git rev-parse HEAD)" ]; then
    base=$(git rev-parse -q --verify HEAD~1 || true)
  fi
  if [ -z "$base" ]; then
    echo "check_tidy: no merge base with ${SEMIREG_TIDY_BASE:-main}: checking every file" >&2
  else
    mapfile -t changed < <( { git diff --name-only "$base" -- '*.cpp' '*.hpp'; git ls-files -m -o --exclude-standard -- '*.cpp' '*.hpp'; } | sort -u)
    selected=()
    for u in "${units[@]}"; do
      for c in "${changed[@]}"; do
        if [ "$u" = "$c" ] || { [[ "$c" == *.hpp ]] && grep -q "$(basename "$c")\"" "$u"; }; then
          selected+=("$u")
          break
        fi
      done
    done
    units=("${selected[@]+"${selected[@]}"}")
  fi
fi
if [ ${#units[@]} -eq 0 ]; then
  echo "check_tidy: no project C++ file changed since the merge base: nothing to check" >&2
  exit 0
fi
start=$(date +%s)
echo "check_tidy: clang-tidy on ${#units[@]} files, $(nproc) jobs" >&2
# run-clang-tidy takes regular expressions: anchor each path.
regexes=()
for u in "${units[@]}"; do regexes+=("$(printf '%s' "$here/$u" | sed 's/[.[\*^$()+?{|]/\\&/g')\$"); done
log=$(mktemp)
trap 'rm -f "$log"' EXIT
# The database is GCC's: clang does not know GCC-only options such as simplify.cpp's
# -Wno-error=maybe-uninitialized, which is no finding of the code.
if ! "$runner" -quiet -p "$build" -j "$(nproc)" -extra-arg=-Wno-unknown-warning-option \
       "${regexes[@]}" >"$log" 2>&1 ||
   grep -q "error:\|warning:" "$log"; then
  grep -A3 "error:\|warning:" "$log" | head -80 >&2
  echo "check_tidy: FAILED ($(grep -c 'error:\|warning:' "$log") diagnostics; $(( $(date +%s) - start )) s)" >&2
  exit 1
fi
echo "check_tidy: ${#units[@]} files clean in $(( $(date +%s) - start )) s" >&2
