#!/usr/bin/env bash
# The test command (README, and what CI runs): set up (packages, meshes, Release build),
# then run the default test suite (everything not labelled `slow`; it includes the catalog
# sweep `TopologySweep`, label `sweep`, 2.5-5 minutes on one core).
#   scripts/test.sh            default suite
#   scripts/test.sh --slow     the slow end-to-end tests too
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
labels=(-LE slow)
[ "${1:-}" = "--slow" ] && labels=()

bash "$here/scripts/setup.sh"
# Habits: the tree is clang-formatted (seconds) and clang-tidy clean (.clang-tidy; the files
# changed against main, in parallel: scripts/check_tidy.sh --all checks everything).
bash "$here/scripts/check_format.sh"
bash "$here/scripts/check_tidy.sh" "$here/build"
tests_start=$(date +%s)
# --no-tests=error: a label or build mistake that selects nothing fails instead of passing.
ctest --test-dir "$here/build" "${labels[@]}" --no-tests=error --output-on-failure -j"$(nproc)" --timeout 600
echo "test: ctest done in $(( $(date +%s) - tests_start )) s" >&2

# Sanitizers: AddressSanitizer + UndefinedBehaviorSanitizer on the input/validation tests
# (io_sanitize_test, on the CGAL-free I/O foundation semireg_domain_io) and on the decomposition
# of small inputs (decompose_sanitize_test: libdomain with the sanitizers, no libmultires, no
# tool). Warnings are not errors here (-O2 and the sanitizers give other flow warnings than the
# Release build, which has -Werror).
asan="$here/build-asan"
# The decomposition tests under the sanitizers need all of libdomain (CGAL, Embree) built with
# ASan: about 8 more minutes on 2 cores, which would take CI past its budget, so they run with
# --slow only (the io/validation tests always run).
asan_targets=(io_sanitize_test)
[ ${#labels[@]} -eq 0 ] && asan_targets+=(decompose_sanitize_test)
echo "test: sanitizer build of ${asan_targets[*]} in $asan" >&2
cmake -S "$here" -B "$asan" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSEMIREG_SANITIZE=ON \
  -DSEMIREG_WERROR=OFF >&2
cmake --build "$asan" --target "${asan_targets[@]}" -j"$(nproc)" >&2
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
"$asan/tests/io_sanitize_test" --gtest_brief=1
if [ ${#labels[@]} -eq 0 ]; then
# Small inputs only: icospheres, a torus next to an icosphere, head.off (2918 faces, 3 loops).
asan_start=$(date +%s)
"$asan/tests/decompose_sanitize_test" --gtest_brief=1 --gtest_filter='DecomposeObserver.*:Progress.*:DumpPalette.*:DecomposeTopology.three_boundary_loops:DecomposeTopology.tiny_component_is_used_as_is:DecomposeTopology.bad_min_component_faces_is_rejected'
echo "test: decomposition under the sanitizers in $(( $(date +%s) - asan_start )) s" >&2
fi
unset ASAN_OPTIONS UBSAN_OPTIONS

# Fuzzing: one libFuzzer target per reader (the four mesh formats and .smr), ~15 s each on the
# seed corpus in fuzz/corpus/.
# Needs clang and libclang-rt-14-dev (setup.sh installs both); skipped with a note otherwise.
if command -v clang++ >/dev/null 2>&1 && ls /usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  fuzz="$here/build-fuzz"
  echo "test: fuzzing the readers (build in $fuzz)" >&2
  CC=clang CXX=clang++ cmake -S "$here" -B "$fuzz" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DSEMIREG_FUZZ=ON -DSEMIREG_BUILD_TESTS=OFF -DSEMIREG_WERROR=OFF >&2
  cmake --build "$fuzz" --target fuzz_off fuzz_obj fuzz_ply fuzz_stl fuzz_smr -j"$(nproc)" >&2
  for fmt in off obj ply stl smr; do
    work="$fuzz/corpus/$fmt"
    mkdir -p "$work"
    # New inputs go to $work; the checked-in seeds stay read-only. A crash stops the script.
    "$fuzz/fuzz/fuzz_$fmt" -max_total_time="${SEMIREG_FUZZ_SECONDS:-15}" -max_len=65536 -rss_limit_mb=2048 \
      -timeout=10 -artifact_prefix="$fuzz/crash-$fmt-" -print_final_stats=0 "$work" "$here/fuzz/corpus/$fmt" \
      2>"$fuzz/fuzz_$fmt.log" || { tail -50 "$fuzz/fuzz_$fmt.log" >&2; echo "test: fuzz_$fmt FAILED" >&2; exit 1; }
    echo "test: fuzz_$fmt ok ($(grep -o 'Done [0-9]* runs in [0-9]* second(s)' "$fuzz/fuzz_$fmt.log" | tail -1))" >&2
  done
else
  echo "test: clang/libFuzzer not found, fuzzing skipped" >&2
fi
