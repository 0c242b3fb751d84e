#!/usr/bin/env bash
# The pictures of docs/editing.md, reproducibly: convert the mushroom, write its level-0 cage as
# OBJ, move the cap's cage vertices up with bench/move_cage.py (the edit a modelling tool would
# make), `semireg edit --replace-level 0`, and the --detail-gain all=0 / all=2 pair on the mushroom
# and bunny00; render each before/after with bench/render_mesh.py (numpy z-buffer, PNG).
#   bash bench/render_edit.sh [OUTDIR]      (default out/render_edit; PNGs also go to docs/img/)
# SEMIREG=path/to/semireg overrides build/tools/semireg. Needs /usr/bin/python3 with numpy
# (python3-numpy, in scripts/setup.sh).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
semireg=${SEMIREG:-$here/build/tools/semireg}
out=${1:-$here/out/render_edit}
img=$here/docs/img
py=/usr/bin/python3
render="$py $here/bench/render_mesh.py"
mkdir -p "$out" "$img"
cd "$out"
run() { echo "+ $*"; "$@"; }

# 1. the hierarchy and its level-0 cage (the README's three commands, step by step)
run "$semireg" convert "$here/data/meshes/mushroom.off" -o mushroom.smr
run "$semireg" levels mushroom.smr -o cage --level 0 --format obj
run "$semireg" levels mushroom.smr -o before --limit
# 2. the modelling-tool step: every cage vertex above z = 0.05 (the cap) moves up by 0.2
moved=$($py "$here/bench/move_cage.py" cage/level_0.obj moved.obj --zmin 0.05 --rmax 10 --by 0,0,0.2)
echo "moved cage vertices (0-based): $moved"
# 3. the edit: finer levels follow in their new frames
run "$semireg" edit mushroom.smr -o edited.smr --replace-level 0 moved.obj
run "$semireg" levels edited.smr -o edited --limit
run $render "$img/edit_mushroom_cap.png" before/limit.obj:cage/level_0.obj \
  edited/limit.obj:moved.obj --mark "$moved" --size 800x400 --view 30,20

# 4. detail gain: 0 smooths every level's details away, 2 doubles them
for spec in mushroom:z:30,20 bunny00:y:20,10; do  # mesh:up axis:azimuth,elevation
  IFS=: read -r mesh up view <<<"$spec"
  [ "$mesh" = mushroom ] || run "$semireg" convert "$here/data/meshes/$mesh.off" -o $mesh.smr
  [ "$mesh" = mushroom ] || run "$semireg" levels $mesh.smr -o before_$mesh --limit
  src=$([ "$mesh" = mushroom ] && echo before || echo before_$mesh)
  for g in 0 2; do
    run "$semireg" edit $mesh.smr -o ${mesh}_gain$g.smr --detail-gain all=$g
    run "$semireg" levels ${mesh}_gain$g.smr -o ${mesh}_gain$g --limit
  done
  run $render "$img/edit_${mesh}_gain.png" ${mesh}_gain0/limit.obj $src/limit.obj \
    ${mesh}_gain2/limit.obj --size 1200x400 --up $up --view $view
done
ls -la "$img"/edit_*.png
