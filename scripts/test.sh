#!/usr/bin/env bash
# The test command (README, and what CI runs): set up (packages, meshes, Release build),
# then run the default test suite (everything not labelled `slow`).
#   scripts/test.sh            default suite
#   scripts/test.sh --slow     the slow end-to-end tests too
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
labels=(-LE slow)
[ "${1:-}" = "--slow" ] && labels=()

bash "$here/scripts/setup.sh"
ctest --test-dir "$here/build" "${labels[@]}" --output-on-failure -j"$(nproc)" --timeout 600
