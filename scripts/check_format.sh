#!/usr/bin/env bash
# The formatting habit (issue 14 item 7): every tracked C++ file is as .clang-format (Google,
# 100 columns) formats it. Run by scripts/test.sh; fix with
#   git ls-files '*.cpp' '*.hpp' | xargs clang-format -i
# (clang-format 14 aligns some trailing comments only on a second pass: run it twice).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$here"
if ! command -v clang-format >/dev/null 2>&1; then
  echo "check_format: clang-format not found (setup.sh installs it)" >&2
  exit 1
fi
bad=$(git ls-files '*.cpp' '*.hpp' | xargs clang-format --dry-run 2>&1 | grep -o '^[^:]*:[0-9]*' | sort -u || true)
if [ -n "$bad" ]; then
  echo "check_format: these lines are not clang-formatted (first 20):" >&2
  echo "$bad" | head -20 >&2
  echo "check_format: fix with: git ls-files '*.cpp' '*.hpp' | xargs clang-format -i" >&2
  exit 1
fi
echo "check_format: $(git ls-files '*.cpp' '*.hpp' | wc -l) files formatted" >&2
