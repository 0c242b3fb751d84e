#!/usr/bin/env python3
# Usage: table.py BEFORE_DIR AFTER_DIR: per mesh, the finest control mesh's folds / self-intersections
# and every level's limit RMS (% of the diagonal), before -> after, from the convert reports.
import json, os, sys
b, a = sys.argv[1], sys.argv[2]
print("| mesh | folds>120 | zero-area | coincident | self-int pairs | finest ctrl mean % | limit RMS % per level (before -> after, change) | repaired |")
print("|---|---|---|---|---|---|---|---|")
for m in ["bunny00", "fandisk", "mushroom", "elephant", "cow", "femur"]:
    try:
        jb, ja = [json.load(open(os.path.join(d, m + ".json"))) for d in (b, a)]
    except Exception:
        continue
    qb, qa = jb["levels"][-1]["control_quality"], ja["levels"][-1]["control_quality"]
    f = lambda k: f"{qb[k]} -> {qa[k]}"
    rms = []
    for lb, la in zip(jb["levels"], ja["levels"]):
        x = lb["limit_error"]["input_to_remesh"]["rms_percent"]
        y = la["limit_error"]["input_to_remesh"]["rms_percent"]
        rms.append(f"L{lb['level']} {x:.4f}->{y:.4f} ({100*(y/x-1):+.1f}%)")
    fc = lambda j: j.get("finest_control_error", {}).get("input_to_remesh", {}).get("mean_percent", float("nan"))
    print(f"| {m} | {qb['folds']['over_120']} -> {qa['folds']['over_120']} | {f('zero_area_faces')} | "
          f"{f('coincident_vertices')} | {f('self_intersecting_pairs')} | {fc(jb):.4f} -> {fc(ja):.4f} | "
          f"{'; '.join(rms)} | {ja['repair']['samples_moved']} |")
