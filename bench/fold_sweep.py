#!/usr/bin/env python3
"""Quick sweep for fair cages (issue 11): convert each mesh once per configuration and print, per
level, the control mesh's folds (> 120 deg, % of interior edges, from the convert report's
control_quality) and the limit surface's symmetric RMS (% of the diagonal). Cheaper than
bench/fold_table.py (no levels dump, no compare of the control meshes).

  python3 bench/fold_sweep.py --tool build/tools/semireg --out out/sweep \
      --config base="" --config anchor1="--anchor 1" [--meshes bunny00,fandisk] [--levels 5]
      [--domains decompose,simplify]
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time


def run_one(tool, mesh, dom, L, args, out):
    rep = out + ".json"
    t = time.time()
    r = subprocess.run([tool, "-q", "convert", mesh, "--levels", str(L), "--domain", dom, "-o",
                        out + ".smr", "--report", rep, "--errors", "all"] + args,
                       capture_output=True, text=True)
    secs = time.time() - t
    if r.returncode != 0:
        return {"error": r.stderr.strip()[:200]}
    j = json.load(open(rep))
    row = {"seconds": secs, "levels": []}
    for lv in j["levels"]:
        e = lv["limit_error"]
        rms = math.sqrt(0.5 * (e["remesh_to_input"]["rms_percent"] ** 2 +
                               e["input_to_remesh"]["rms_percent"] ** 2))
        q = lv["control_quality"]
        row["levels"].append({"fold_pct": q["folds"]["percent_over_120"], "rms": rms,
                              "zero_area": q["zero_area_faces"],
                              "coincident": q["coincident_vertices"],
                              "self_int": q["self_intersecting_pairs"]})
    return row


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--tool", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--mesh-dir", default="data/meshes")
    p.add_argument("--meshes", default="bunny00,fandisk,mushroom,elephant")
    p.add_argument("--domains", default="decompose")
    p.add_argument("--levels", default="5")
    p.add_argument("--config", action="append", required=True, help="NAME=ARGS")
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    res = {}
    for c in a.config:
        name, _, args = c.partition("=")
        for m in a.meshes.split(","):
            for dom in a.domains.split(","):
                for L in [int(x) for x in a.levels.split(",")]:
                    tag = f"{m}-{dom}-L{L}"
                    row = run_one(a.tool, os.path.join(a.mesh_dir, m + ".off"), dom, L,
                                  args.split(), os.path.join(a.out, f"{name}-{tag}"))
                    res.setdefault(tag, {})[name] = row
                    if "error" in row:
                        print(f"{name} {tag}: {row['error']}", flush=True)
                        continue
                    lv = row["levels"]
                    folds = " ".join(f"{x['fold_pct']:.1f}" for x in lv)
                    rms = " ".join(f"{x['rms']:.4f}" for x in lv)
                    f = lv[-1]
                    print(f"{name:12s} {tag:22s} folds% [{folds}] rms% [{rms}] finest za/co/si "
                          f"{f['zero_area']}/{f['coincident']}/{f['self_int']} {row['seconds']:.1f}s",
                          flush=True)
    json.dump(res, open(os.path.join(a.out, "sweep.json"), "w"), indent=1)


if __name__ == "__main__":
    main()
