#!/usr/bin/env python3
"""Quick sweep for fair cages (issue 11): convert each mesh once per configuration and print, per
level, the control mesh's folds (> 120 deg, % of interior edges, from the convert report's
control_quality) and the limit surface's symmetric RMS (% of the diagonal). With --cage also
each level's control mesh against the input (`semireg levels`, then `semireg compare`,
--cage-samples per direction): its Hausdorff distance and the ratio to its limit surface's
(issue 11 asks <= 3). Cheaper than bench/fold_table.py (no `semireg info` of every level).

  python3 bench/fold_sweep.py --tool build/tools/semireg --out out/sweep \
      --config base="" --config anchor1="--anchor 1" [--meshes bunny00,fandisk] [--levels 5,6]
      [--domains decompose,simplify] [--cage] [--tool-for NAME=OTHER_TOOL]
  python3 bench/fold_sweep.py --table OUT/sweep.json [--before NAME --after NAME]

--summary prints, per configuration, how many coarse levels (0-3) fold on <= 2 % of their interior
edges, the mean fold % per coarse level, and (against --before) how many levels' limit RMS rise by
more than 10 % and the largest rise; only the runs every named configuration finished count.
--table prints the markdown table (per mesh x domain x L x level: folds, control-mesh Hausdorff,
limit Hausdorff, their ratio, limit RMS) of a finished sweep, before / after when two
configurations are named (--after A,B: several after-columns). --tool-for runs one configuration with another build (an old commit).
Every finished row is written to OUT/sweep.json at once, so an interrupted sweep keeps its rows.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time


def cage_errors(tool, mesh, smr, num_levels, samples):
    """Control mesh of every level vs the input: Hausdorff and RMS in % of the diagonal."""
    d = smr + ".levels"
    r = subprocess.run([tool, "-q", "levels", smr, "-o", d], capture_output=True, text=True)
    if r.returncode != 0:
        return [None] * num_levels
    out = []
    for j in range(num_levels):
        c = subprocess.run([tool, "-q", "compare", "--json", "--samples", str(samples), mesh,
                            os.path.join(d, f"level_{j}.obj")], capture_output=True, text=True)
        if c.returncode != 0:
            out.append(None)
            continue
        cj = json.loads(c.stdout)
        out.append({"hausdorff": cj["hausdorff_percent"], "rms": 100.0 * cj["rms"] / cj["diagonal"]})
    return out


def run_one(tool, mesh, dom, L, args, out, cage=0):
    rep = out + ".json"
    t = time.time()
    r = subprocess.run([tool, "-q", "convert", mesh, "--levels", str(L), "--domain", dom, "-o",
                        out + ".smr", "--report", rep, "--errors", "all"] + args,
                       capture_output=True, text=True)
    secs = time.time() - t
    if r.returncode != 0:
        return {"error": r.stderr.strip()[:200]}
    j = json.load(open(rep))
    row = {"seconds": secs, "base_faces": j["base"]["faces"], "levels": []}
    for lv in j["levels"]:
        e = lv["limit_error"]
        rms = math.sqrt(0.5 * (e["remesh_to_input"]["rms_percent"] ** 2 +
                               e["input_to_remesh"]["rms_percent"] ** 2))
        q = lv["control_quality"]
        row["levels"].append({"fold_pct": q["folds"]["percent_over_120"], "rms": rms,
                              "limit_hausdorff": e["hausdorff_percent"],
                              "zero_area": q["zero_area_faces"],
                              "coincident": q["coincident_vertices"],
                              "self_int": q["self_intersecting_pairs"]})
    if cage:
        for lv, c in zip(row["levels"], cage_errors(tool, mesh, out + ".smr", len(row["levels"]),
                                                    cage)):
            if c:
                lv["ctrl_hausdorff"], lv["ctrl_rms"] = c["hausdorff"], c["rms"]
    return row


def fmt(v, p):
    return "-" if v is None else f"{v:.{p}f}"


def print_table(res, before, after):
    """Markdown: one row per run and level; `before / after [/ ...]` cells when more are named."""
    cols = [("fold_pct", "folds % >120", 1), ("ctrl_hausdorff", "ctrl H %", 2),
            ("limit_hausdorff", "limit H %", 3), ("ratio", "ctrl/limit H", 2),
            ("rms", "limit RMS %", 4)]
    names = [before] + (after.split(",") if after else [])
    head = ["mesh", "domain", "L", "level"] + [c[1] for c in cols]
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    for tag in sorted(res):
        runs = [res[tag].get(n, {"error": "not run"}) for n in names]
        m, dom, L = tag.rsplit("-", 2)
        if any("error" in r for r in runs):
            print(f"| {m} | {dom} | {L[1:]} | - | " + "; ".join(r.get("error", "ok")[:60] for r in runs)
                  + " |")
            continue
        for j in range(max(len(r["levels"]) for r in runs)):
            cells = [m, dom, L[1:], str(j)]
            for key, _, p in cols:
                vals = []
                for r in runs:
                    lv = r["levels"][j] if j < len(r["levels"]) else {}
                    v = lv.get(key)
                    if key == "ratio" and lv.get("ctrl_hausdorff") is not None:
                        v = lv["ctrl_hausdorff"] / max(1e-12, lv["limit_hausdorff"])
                    vals.append(fmt(v, p))
                cells.append(" / ".join(vals))
            print("| " + " | ".join(cells) + " |")


def print_summary(res, before, names):
    """Per configuration: coarse levels <= 2 % folds, mean fold % per level 0-3, RMS rises."""
    tags = [t for t in sorted(res) if all(n in res[t] and "error" not in res[t][n]
                                          for n in [before] + names)]
    print(f"{len(tags)} runs: " + ", ".join(tags))
    print("| config | levels 0-3 <= 2 % folds | mean folds % levels 0 / 1 / 2 / 3 | "
          "levels with limit RMS > +10 % | largest rise |")
    print("|---|---|---|---|---|")
    for n in [before] + names:
        ok, tot, per, over, worst, nlev = 0, 0, [[] for _ in range(4)], 0, 0.0, 0
        for t in tags:
            lv, lb = res[t][n]["levels"], res[t][before]["levels"]
            for j, x in enumerate(lv):
                if j < 4 and j < len(lv) - 1:
                    tot += 1
                    ok += x["fold_pct"] <= 2.0
                    per[j].append(x["fold_pct"])
                rise = x["rms"] / max(1e-12, lb[j]["rms"]) - 1.0
                nlev += 1
                over += rise > 0.10
                worst = max(worst, rise)
        means = " / ".join(f"{sum(v) / len(v):.2f}" if v else "-" for v in per)
        print(f"| {n} | {ok} / {tot} | {means} | {over} / {nlev} | {100 * worst:+.1f} % |")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--tool")
    p.add_argument("--out")
    p.add_argument("--tool-for", action="append", default=[], help="NAME=TOOL")
    p.add_argument("--cage", action="store_true", help="also each level's control mesh vs input")
    p.add_argument("--cage-samples", type=int, default=30000)
    p.add_argument("--table")
    p.add_argument("--before")
    p.add_argument("--summary", action="store_true")
    p.add_argument("--after")
    p.add_argument("--mesh-dir", default="data/meshes")
    p.add_argument("--meshes", default="bunny00,fandisk,mushroom,elephant")
    p.add_argument("--domains", default="decompose")
    p.add_argument("--levels", default="5")
    p.add_argument("--config", action="append", default=[], help="NAME=ARGS")
    a = p.parse_args()
    if a.table:
        res = json.load(open(a.table))
        first = next(iter(next(iter(res.values())))) if res else None
        if a.summary:
            print_summary(res, a.before or first, a.after.split(",") if a.after else [])
            return
        print_table(res, a.before or first, a.after)
        return
    if not (a.tool and a.out and a.config):
        p.error("--tool, --out and --config are needed to run a sweep")
    tools = dict(t.partition("=")[::2] for t in a.tool_for)
    os.makedirs(a.out, exist_ok=True)
    path = os.path.join(a.out, "sweep.json")
    res = json.load(open(path)) if os.path.exists(path) else {}
    for c in a.config:
        name, _, args = c.partition("=")
        for m in a.meshes.split(","):
            for dom in a.domains.split(","):
                for L in [int(x) for x in a.levels.split(",")]:
                    tag = f"{m}-{dom}-L{L}"
                    row = run_one(tools.get(name, a.tool), os.path.join(a.mesh_dir, m + ".off"),
                                  dom, L, args.split(), os.path.join(a.out, f"{name}-{tag}"),
                                  a.cage_samples if a.cage else 0)
                    res.setdefault(tag, {})[name] = row
                    json.dump(res, open(path, "w"), indent=1)
                    if "error" in row:
                        print(f"{name} {tag}: {row['error']}", flush=True)
                        continue
                    lv = row["levels"]
                    folds = " ".join(f"{x['fold_pct']:.1f}" for x in lv)
                    rms = " ".join(f"{x['rms']:.4f}" for x in lv)
                    ratio = " ".join(f"{x['ctrl_hausdorff'] / max(1e-12, x['limit_hausdorff']):.2f}"
                                     if "ctrl_hausdorff" in x else "-" for x in lv)
                    f = lv[-1]
                    print(f"{name:12s} {tag:22s} folds% [{folds}] rms% [{rms}] ctrl/limit H [{ratio}] "
                          f"finest za/co/si {f['zero_area']}/{f['coincident']}/{f['self_int']} "
                          f"{row['seconds']:.1f}s", flush=True)


if __name__ == "__main__":
    main()
