#!/usr/bin/env python3
"""Fold statistics and errors per hierarchy level (issue 11): the evidence for fair cages.

  run:   convert every mesh (decomposition and/or simplify base), write its levels, and measure
         each level's control mesh with `semireg info --json` (folds > 120 deg in % of interior
         edges, coincident vertices and zero-area faces as the validation found them, CGAL
         self-intersections) and `semireg compare` (control mesh vs input), plus the limit
         errors of the convert report. Rows go to OUT/rows.json.
  table: side-by-side markdown table of two runs (before / after).

  python3 bench/fold_table.py run --tool build/tools/semireg --out out/folds/new [--levels 5]
      [--meshes bunny00,fandisk,...] [--domains decompose,simplify] [--measure-tool T] [-- ARGS]
  python3 bench/fold_table.py table out/folds/old/rows.json out/folds/new/rows.json

--tool converts (an old build works: run it with LD_LIBRARY_PATH set); --measure-tool (default
--tool) measures, so that old and new hierarchies are measured by the same code. Convert arguments
after `--` (e.g. `-- --fairness 0`) go to every convert.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

MESHES = "bunny00,fandisk,mushroom,head,cow,femur,elephant,mannequin-devil"


def sh(args):
    r = subprocess.run(args, capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr


def measure_level(tool, mesh, obj):
    code, out, err = sh([tool, "-q", "info", "--json", obj])
    if code != 0:
        return {"info_error": err.strip()}
    j = json.loads(out)
    q, c = j["quality"], j["checks"]
    row = {
        "fold_pct": q["folds"]["percent_over_120"],
        "folds_120": q["folds"]["over_120"],
        "faces_touching_fold": q["faces_touching_fold"],
        "zero_area": c["zero_area_faces"],
        "coincident": c["coincident_vertices"],
        "self_intersections": q["self_intersecting_pairs"],
    }
    code, out, err = sh([tool, "-q", "compare", "--json", "--samples", "60000", mesh, obj])
    if code == 0:
        cj = json.loads(out)
        row["ctrl_hausdorff_pct"] = cj["hausdorff_percent"]
        row["ctrl_rms_pct"] = 100.0 * cj["rms"] / cj["diagonal"]
    return row


def run(a, convert_args):
    os.makedirs(a.out, exist_ok=True)
    measure = a.measure_tool or a.tool
    rows = []
    for name in a.meshes.split(","):
        mesh = os.path.join(a.mesh_dir, name + ".off")
        for dom in a.domains.split(","):
            for L in [int(x) for x in a.levels.split(",")]:
                tag = f"{name}-{dom}-L{L}"
                smr, rep, lv = (os.path.join(a.out, tag + e) for e in (".smr", ".json", "_levels"))
                t = time.time()
                code, _, err = sh([a.tool, "-q", "convert", mesh, "--levels", str(L), "--domain",
                                   dom, "-o", smr, "--report", rep, "--errors", "all"] + convert_args)
                secs = time.time() - t
                if code != 0:
                    rows.append({"mesh": name, "domain": dom, "L": L, "error": err.strip()[:200]})
                    print(f"{tag}: convert exit {code}", file=sys.stderr)
                    continue
                sh([a.tool, "-q", "levels", smr, "-o", lv])
                r = json.load(open(rep))
                diag = r["input"]["diagonal"]
                for lvl in r["levels"]:
                    j = lvl["level"]
                    e = lvl["limit_error"]
                    row = {"mesh": name, "domain": dom, "L": L, "level": j, "convert_s": secs,
                           "base_faces": r["base"]["faces"]}
                    row["limit_hausdorff_pct"] = e["hausdorff_percent"]
                    # symmetric RMS of the two directions (same number of samples each)
                    row["limit_rms_pct"] = math.sqrt(0.5 * (e["remesh_to_input"]["rms_percent"] ** 2 +
                                                            e["input_to_remesh"]["rms_percent"] ** 2))
                    row["limit_mean_pct"] = e["remesh_to_input"]["mean_percent"]
                    row.update(measure_level(measure, mesh, os.path.join(lv, f"level_{j}.obj")))
                    rows.append(row)
                print(f"{tag}: {secs:.1f} s", file=sys.stderr)
                json.dump(rows, open(os.path.join(a.out, "rows.json"), "w"), indent=1)
    json.dump(rows, open(os.path.join(a.out, "rows.json"), "w"), indent=1)
    print_table(rows, None)


def fmt(v, p=2):
    if v is None:
        return "-"
    return f"{v:.{p}f}" if isinstance(v, float) else str(v)


def print_table(old, new):
    key = lambda r: (r["mesh"], r["domain"], r["L"], r.get("level", -1))
    o = {key(r): r for r in old}
    n = {key(r): r for r in new} if new is not None else {}
    cols = [("fold_pct", "fold % >120", 1), ("zero_area", "zero-area", 0),
            ("coincident", "coinc.", 0), ("self_intersections", "self-int", 0),
            ("ctrl_hausdorff_pct", "ctrl H %", 2), ("ctrl_rms_pct", "ctrl RMS %", 3),
            ("limit_hausdorff_pct", "limit H %", 3), ("limit_rms_pct", "limit RMS %", 4)]
    both = new is not None
    head = ["mesh", "domain", "L", "level"] + [
        c[1] + (" before / after" if both else "") for c in cols]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for k in sorted(set(o) | set(n)):
        a, b = o.get(k, {}), n.get(k, {})
        cells = [k[0], k[1], str(k[2]), str(k[3])]
        if "error" in a or "error" in b:
            cells += [("before: " + a.get("error", "ok") + "; after: " + b.get("error", "ok"))[:80]]
            print("| " + " | ".join(cells) + " |")
            continue
        for c, _, p in cols:
            cells.append(fmt(a.get(c), p) + (" / " + fmt(b.get(c), p) if both else ""))
        print("| " + " | ".join(cells) + " |")


def main():
    argv = sys.argv[1:]
    convert_args = []
    if "--" in argv:
        i = argv.index("--")
        argv, convert_args = argv[:i], argv[i + 1:]
    p = argparse.ArgumentParser()
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--tool", required=True)
    r.add_argument("--measure-tool")
    r.add_argument("--out", required=True)
    r.add_argument("--mesh-dir", default="data/meshes")
    r.add_argument("--meshes", default=MESHES)
    r.add_argument("--domains", default="decompose,simplify")
    r.add_argument("--levels", default="5")
    t = sub.add_parser("table")
    t.add_argument("before")
    t.add_argument("after", nargs="?")
    a = p.parse_args(argv)
    if a.cmd == "run":
        run(a, convert_args)
    else:
        print_table(json.load(open(a.before)), json.load(open(a.after)) if a.after else None)


if __name__ == "__main__":
    main()
