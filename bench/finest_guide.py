#!/usr/bin/env python3
"""Usage: finest_guide.py BEFORE_DIR AFTER_DIR [MESH...]

Per mesh, from the convert reports that bench/finest_guide.sh wrote into two directories: the
finest control mesh's folds > 120 deg, zero-area faces, coincident vertices and self-intersecting
face pairs (the report's control_quality), the finest limit surface's input -> remesh RMS and every
level's, in % of the diagonal, before -> after, and the first pass's guards."""
import json
import os
import sys

MESHES = ["bunny00", "fandisk", "mushroom", "head", "cow", "femur", "elephant", "mannequin-devil"]


def load(d, m):
    try:
        with open(os.path.join(d, m + ".json")) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def rms(level):
    return level["limit_error"]["input_to_remesh"]["rms_percent"]


def main():
    before, after = sys.argv[1], sys.argv[2]
    meshes = sys.argv[3:] or MESHES
    print("| mesh | folds>120 | zero-area | coincident | self-int pairs | finest limit RMS % "
          "(change) | limit RMS % per level, before -> after | first-pass guards |")
    print("|---|---|---|---|---|---|---|---|")
    for m in meshes:
        jb, ja = load(before, m), load(after, m)
        if jb is None or ja is None:
            print(f"| {m} | not converted | | | | | | |")
            continue
        qb, qa = jb["levels"][-1]["control_quality"], ja["levels"][-1]["control_quality"]
        pair = lambda k: f"{qb[k]} -> {qa[k]}"
        fb, fa = rms(jb["levels"][-1]), rms(ja["levels"][-1])
        per = "; ".join(f"L{lb['level']} {rms(lb):.4f}->{rms(la):.4f}"
                        for lb, la in zip(jb["levels"], ja["levels"]))
        gb, ga = jb["resample_first_pass"]["guards"], ja["resample_first_pass"]["guards"]
        print(f"| {m} | {qb['folds']['over_120']} -> {qa['folds']['over_120']} | "
              f"{pair('zero_area_faces')} | {pair('coincident_vertices')} | "
              f"{pair('self_intersecting_pairs')} | {fb:.4f} -> {fa:.4f} "
              f"({100 * (fa / fb - 1):+.1f} %) | {per} | {gb} -> {ga} |")


if __name__ == "__main__":
    main()
