#!/usr/bin/env python3
"""Issue 12: the feature-aligned base against QEM simplification at the same base size.

For every mesh of the paper set, `semireg convert --base-faces N --levels L` with the
decomposition (base shaping on, and off with --shape-angle 0) and with --domain simplify; prints a
markdown table of the finest level's limit-surface error (mean -> input, symmetric RMS, Hausdorff;
% of the bounding-box diagonal), the base's smallest 3D angle, the epsilon the search chose and
the ratios decomposition / QEM. N per mesh: the decomposition's default base size of
docs/benchmarks.md (the sizes a user gets without --base-faces).

    bench/base_size_table.py [--tool build/tools/semireg] [--meshes data/meshes] [--levels 5]
                             [--out out/base_size] [--only mushroom,head] [--no-shape-off]
                             [--configs decompose,decompose-noshape,simplify]
                             [--decompose-options '--steiner-area 3'] [--options '--creases none']
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

# mesh -> N (the decomposition's default base size, docs/benchmarks.md, commit 28fc8ab)
SIZES = {"mushroom": 152, "head": 265, "bunny00": 498, "fandisk": 216, "cow": 456, "femur": 424,
         "elephant": 720, "mannequin-devil": 473}


def get(d, *keys, default=None):
    for k in keys:
        if not isinstance(d, dict) or k not in d or d[k] is None:
            return default
        d = d[k]
    return d


def convert(args, mesh, name, tag, extra):
    os.makedirs(args.out, exist_ok=True)
    smr = os.path.join(args.out, f"{name}.{tag}.smr")
    rep = os.path.join(args.out, f"{name}.{tag}.json")
    cmd = [args.tool, "-q", "convert", mesh, "-o", smr, "--levels", str(args.levels), "--report", rep,
           "--errors", "finest"] + extra
    t = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    sec = time.perf_counter() - t
    if p.returncode != 0:
        last = (p.stderr.strip().splitlines() or [""])[-1]
        return {"error": f"exit {p.returncode}: {last[:160]}"}
    with open(rep) as f:
        r = json.load(f)
    fin = [l for l in get(r, "levels", default=[]) if l.get("limit_error")][-1]["limit_error"]
    a, b = fin["remesh_to_input"], fin["input_to_remesh"]
    dec = get(r, "base", "decompose")
    out = {
        "faces": get(r, "base", "faces"),
        "mean": a["mean_percent"],
        "rms": math.sqrt(0.5 * (a["rms_percent"] ** 2 + b["rms_percent"] ** 2)),
        "hausdorff": fin["hausdorff_percent"],
        "min_angle": get(dec, "base", "min_angle_deg", default=get(r, "base", "simplify", "min_angle_deg")),
        "epsilon": get(dec, "base_size", "epsilon_percent"),
        "tries": len(get(dec, "base_size", "tries", default=[]) or []),
        "shape": get(dec, "stages", "base_shape"),
        # the finest control mesh's fold edges (dihedral over 120 degrees; docs/finest_table.md)
        "folds": get(get(r, "levels", default=[{}])[-1], "control_quality", "folds", "over_120"),
        "wall": sec,
    }
    return out


def cell(x, f="{:.4f}"):
    return "—" if x is None else f.format(x)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap.add_argument("--tool", default=os.path.join(here, "build", "tools", "semireg"))
    ap.add_argument("--meshes", default=os.path.join(here, "data", "meshes"))
    ap.add_argument("--levels", type=int, default=5)
    ap.add_argument("--out", default=os.path.join(here, "out", "base_size"))
    ap.add_argument("--only", default="")
    ap.add_argument("--no-shape-off", action="store_true", help="skip the decomposition without base shaping")
    ap.add_argument("--configs", default="", help="only these rows: decompose,decompose-noshape,simplify")
    ap.add_argument("--decompose-options", default="",
                    help="more convert options for the decomposition rows, e.g. '--steiner 3'")
    ap.add_argument("--options", default="", help="more convert options for every row, e.g. '--creases none'")
    args = ap.parse_args()
    names = [n for n in SIZES if not args.only or n in args.only.split(",")]
    more = args.decompose_options.split()
    configs = [("decompose", ["--domain", "decompose"] + more)]
    if not args.no_shape_off:
        configs.append(("decompose-noshape", ["--domain", "decompose", "--shape-angle", "0"] + more))
    configs.append(("simplify", ["--domain", "simplify"]))
    if args.configs:
        configs = [c for c in configs if c[0] in args.configs.split(",")]
    results = {}
    print(f"L = {args.levels}; errors of the finest level's limit surface, % of the bounding-box diagonal\n")
    print("| mesh | N | domain | base faces | epsilon % (tries) | base min angle ° | finest mean → input | "
          "finest symmetric RMS | finest Hausdorff | finest folds | s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name in names:
        mesh = os.path.join(args.meshes, name + ".off")
        n = SIZES[name]
        results[name] = {}
        for tag, extra in configs:
            r = convert(args, mesh, name, tag, extra + args.options.split() + ["--base-faces", str(n)])
            results[name][tag] = r
            if "error" in r:
                print(f"| {name} | {n} | {tag} | {r['error']} | | | | | | | |")
                continue
            eps = "—" if r["epsilon"] is None else f"{r['epsilon']:.3g} ({r['tries']})"
            print(f"| {name} | {n} | {tag} | {r['faces']} | {eps} | {cell(r['min_angle'], '{:.1f}')} | "
                  f"{cell(r['mean'])} | {cell(r['rms'])} | {cell(r['hausdorff'])} | {cell(r['folds'], '{}')} | "
                  f"{r['wall']:.1f} |", flush=True)
    print("\nRatios decomposition / QEM (< 1: the feature-aligned base wins):\n")
    print("| mesh | mean | symmetric RMS | Hausdorff |")
    print("|---|---|---|---|")
    wins = {"mean": 0, "rms": 0, "hausdorff": 0}
    worst = {"mean": 0.0, "rms": 0.0, "hausdorff": 0.0}
    for name in names:
        d, s = results[name].get("decompose", {}), results[name].get("simplify", {})
        if "error" in d or "error" in s or not d or not s:
            print(f"| {name} | — | — | — |")
            continue
        ratios = {k: d[k] / s[k] if s[k] > 0 else float("inf") for k in wins}
        for k, v in ratios.items():
            wins[k] += v < 1.0
            worst[k] = max(worst[k], v)
        print(f"| {name} | {ratios['mean']:.2f} | {ratios['rms']:.2f} | {ratios['hausdorff']:.2f} |")
    print(f"\nDecomposition wins: mean {wins['mean']}/{len(names)}, symmetric RMS {wins['rms']}/{len(names)}, "
          f"Hausdorff {wins['hausdorff']}/{len(names)}; largest loss ratio: mean {worst['mean']:.2f}, "
          f"RMS {worst['rms']:.2f}, Hausdorff {worst['hausdorff']:.2f}")
    with open(os.path.join(args.out, "base_size.json"), "w") as f:
        json.dump(results, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
