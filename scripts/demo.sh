#!/usr/bin/env bash
# The main job on the default mesh (README command 1): set up (packages, meshes, Release build),
# then convert data/meshes/mushroom.off into a Loop multiresolution hierarchy and dump its levels.
# Results go to out/ (git-ignored):
#   out/mushroom.smr          the hierarchy (docs/format.md)
#   out/mushroom_report.json  conversion report: base, samples, per-stage times, per-level errors
#   out/mushroom_panels/      the decomposition's Figure 5 panels (param, regions, curves, base)
#   out/mushroom_levels/      level_0.ply ... (control meshes) and limit.ply (limit surface)
#   out/mushroom_report.html  the visual report: run, panels, error plots, 3D viewer (docs/report.md)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
bash "$here/scripts/setup.sh"
semireg="$here/build/tools/semireg"
mesh="$here/data/meshes/mushroom.off"
out="$here/out"
mkdir -p "$out"
"$semireg" info "$mesh"
"$semireg" convert "$mesh" -o "$out/mushroom.smr" --report "$out/mushroom_report.json" \
  --dump-dir "$out/mushroom_panels" --html "$out/mushroom_report.html"
"$semireg" levels "$out/mushroom.smr" -o "$out/mushroom_levels" --format ply --limit
echo
echo "Results in $out:"
echo "  hierarchy        $out/mushroom.smr"
echo "  report (page)    $out/mushroom_report.html  <- open this file in a web browser (no server needed)"
echo "  report (JSON)    $out/mushroom_report.json"
echo "  decomposition    $out/mushroom_panels/ (regions.png, curves.png, triangulation.png, base.obj, ...)"
echo "  levels           $out/mushroom_levels/ (level_J.ply control meshes, limit_J.ply their limit surfaces, limit.ply the finest one)"
echo "Open the .ply/.obj files in MeshLab or Blender."
