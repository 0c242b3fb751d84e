#!/usr/bin/env bash
# The main job on the default mesh (README command 1): set up, then run semireg on
# data/meshes/mushroom.off and leave the results in out/.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$here/scripts/setup.sh"
semireg="$here/build/tools/semireg"
mesh="$here/data/meshes/mushroom.off"
out="$here/out"
mkdir -p "$out"
"$semireg" info "$mesh"
