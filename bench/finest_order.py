#!/usr/bin/env python3
"""Usage: finest_order.py DIR [MESH...]

The finest faces' order classes (issue 11 item 2) from the convert reports that
bench/finest_guide.sh wrote into DIR: the report's resample.order (resample.hpp OrderReport):
faces touching a fold (> 120 deg) split into reversed (their samples lie on the input in the
opposite orientation to their p^-1 references), wrong-sheet (a sample farther from its reference
than the guide radius), both and neither, plus all reversed / wrong-sheet faces."""
import json
import os
import sys

MESHES = ["bunny00", "fandisk", "mushroom", "head", "cow", "femur", "elephant", "mannequin-devil"]


def main():
    d = sys.argv[1]
    meshes = sys.argv[2:] or MESHES
    print("| mesh | fold edges>120 | faces touching a fold | reversed only | wrong sheet only | "
          "both | neither | all faces: reversed / wrong sheet / total | reordered faces |")
    print("|---|---|---|---|---|---|---|---|---|")
    for m in meshes:
        try:
            with open(os.path.join(d, m + ".json")) as f:
                j = json.load(f)
        except (OSError, ValueError):
            print(f"| {m} | not converted | | | | | | | |")
            continue
        o = j["resample"]["order"]
        folds = j["levels"][-1]["control_quality"]["folds"]["over_120"]
        n = max(o["fold_faces"], 1)
        pct = lambda k: f"{o[k]} ({100.0 * o[k] / n:.0f} %)"
        print(f"| {m} | {folds} | {o['fold_faces']} | {pct('fold_reversed')} | "
              f"{pct('fold_wrong_sheet')} | {pct('fold_both')} | {pct('fold_neither')} | "
              f"{o['reversed']} / {o['wrong_sheet']} / {o['faces']} | {o['reordered_faces']} |")


if __name__ == "__main__":
    main()
