#!/usr/bin/env bash
# The benchmarks (issue 6) with one command: set up and build Release, then run bench/bench.py
# (the paper's table, the QEM baseline side by side, scaling) and keep its tables in
# out/bench/tables.md and its numbers in out/bench/bench.json.
#   bash bench/run.sh [--runs N] [--only paper,baseline,scaling] [--scaling-max FACES]
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$here/scripts/setup.sh"
mkdir -p "$here/out/bench"
cd "$here"
python3 bench/bench.py --tool build/tools/semireg --meshes data/meshes --out out/bench "$@" | tee out/bench/tables.md
