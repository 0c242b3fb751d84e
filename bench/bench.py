#!/usr/bin/env python3
"""semireg benchmarks (issue 6): the paper's table, the simplification baseline side by side,
and scaling. Runs the built `semireg` with --report JSON, takes medians over --runs, prints
markdown tables on stdout and writes everything to OUT/bench.json.

    bench/bench.py --tool build/tools/semireg --meshes data/meshes [--runs 3] [--out out/bench]
                   [--only paper,baseline,scaling] [--scaling-max 1200000]
                   [--check [--from OUT/bench.json]] [--docs docs/benchmarks.md]

--check compares the scaling numbers (measured now, or read back with --from) with the targets
of docs/benchmarks.md ("Targets (issue 6)") and exits 1 when one is missed, 2 when a target's
number is missing or the doc no longer states the target. Run by hand: times are machine-bound.
"""
import argparse
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import time

PAPER_SET = ["mushroom", "head", "bunny00", "fandisk", "cow", "femur", "elephant", "mannequin-devil"]


def find_mesh(meshes, name):
    for ext in (".off", ".obj", ".ply", ".stl"):
        p = os.path.join(meshes, name + ext)
        if os.path.exists(p):
            return p
    return None


def run(cmd):
    """Runs cmd; returns (exit code, seconds, peak RSS in MiB, stderr tail)."""
    t = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    _, status, usage = os.wait4(proc.pid, 0)
    err = proc.stderr.read()
    proc.stderr.close()
    seconds = time.perf_counter() - t
    code = os.waitstatus_to_exitcode(status)
    return code, seconds, usage.ru_maxrss / 1024.0, err.strip().splitlines()[-1:] if err else []


def median(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def get(d, *keys, default=None):
    for k in keys:
        if not isinstance(d, dict) or k not in d or d[k] is None:
            return default
        d = d[k]
    return d


def convert(args, mesh, extra, tag):
    """Median over args.runs of `semireg convert MESH ... --report`; returns a dict or an error."""
    os.makedirs(args.out, exist_ok=True)
    name = os.path.splitext(os.path.basename(mesh))[0]
    smr = os.path.join(args.out, f"{name}.{tag}.smr")
    rep_path = os.path.join(args.out, f"{name}.{tag}.json")
    runs = []
    for _ in range(args.runs):
        code, sec, rss, err = run([args.tool, "-q", "convert", mesh, "-o", smr, "--levels", str(args.levels),
                                   "--report", rep_path, "--errors", "all"] + extra)
        if code != 0:
            return {"error": f"exit {code}: {' '.join(err)}"}
        with open(rep_path) as f:
            runs.append((sec, rss, json.load(f)))
    rep = runs[-1][2]
    out = {"wall": median([r[0] for r in runs]), "rss_mib": max(r[1] for r in runs), "report": rep,
           "smr": smr}
    st = lambda key: median([get(r[2], "seconds", key) for r in runs])
    stage = lambda s: median([get(r[2], "base", "decompose", "stages", s, "seconds", default=0.0) for r in runs])
    out["t"] = {
        "param": (stage("cut") or 0) + (stage("parameterize") or 0),
        "decomposition": sum(stage(s) or 0 for s in ("shape_image", "quantize", "edge_curves", "simplify_curves")),
        "base": sum(stage(s) or 0 for s in ("triangulate", "base_mesh")),
        "base_total": st("base"),
        "resample": sum(x or 0 for x in (st("refine"), st("query"), st("resample"))),
        "analysis": st("analysis"),
        "errors": st("errors"),
        "total": st("total"),
    }
    return out


def read_obj(path):
    v, f = [], []
    with open(path) as fh:
        for line in fh:
            if line.startswith("v "):
                v.append(tuple(map(float, line.split()[1:4])))
            elif line.startswith("f "):
                f.append(tuple(int(t.split("/")[0]) - 1 for t in line.split()[1:4]))
    return v, f


def base_quality(args, smr):
    """Minimum angle (deg) and valence histogram of level 0 of a hierarchy (via semireg levels)."""
    d = smr + ".levels"
    code, _, _, err = run([args.tool, "-q", "levels", smr, "-o", d])
    if code != 0:
        return None
    v, f = read_obj(os.path.join(d, "level_0.obj"))
    min_angle, val = 180.0, {}
    for t in f:
        for k in range(3):
            a, b, c = v[t[k]], v[t[(k + 1) % 3]], v[t[(k + 2) % 3]]
            u = [b[i] - a[i] for i in range(3)]
            w = [c[i] - a[i] for i in range(3)]
            nu, nw = math.sqrt(sum(x * x for x in u)), math.sqrt(sum(x * x for x in w))
            if nu > 0 and nw > 0:
                cos = max(-1.0, min(1.0, sum(u[i] * w[i] for i in range(3)) / (nu * nw)))
                min_angle = min(min_angle, math.degrees(math.acos(cos)))
    deg = [0] * len(v)
    for t in f:
        for i in t:
            deg[i] += 1  # faces per vertex = valence for interior vertices
    for d_ in deg:
        val[d_] = val.get(d_, 0) + 1
    return {"min_angle_deg": min_angle, "valence": dict(sorted(val.items()))}


def pct(x):
    return "—" if x is None else f"{x:.4f}"


def level_errors(rep):
    rows = []
    for l in get(rep, "levels", default=[]):
        e = l.get("limit_error")
        if not e:
            continue
        rows.append((l["level"], l["faces"], e["remesh_to_input"]["mean_percent"], e["remesh_to_input"]["rms_percent"],
                     e["input_to_remesh"]["mean_percent"], e["input_to_remesh"]["rms_percent"], e["hausdorff_percent"],
                     20 * math.log10(100.0 / max(1e-12, math.sqrt(0.5 * (e["remesh_to_input"]["rms_percent"] ** 2 +
                                                                       e["input_to_remesh"]["rms_percent"] ** 2))))))
    return rows


def paper_and_baseline(args, results):
    print("\n## The paper's table (decomposition base)\n")
    print("| mesh | input faces | decomposition faces | base faces | param s | decomposition s | base mesh s | "
          "resampling s | analysis s | total s (no errors) | wall s | peak MiB |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name in PAPER_SET:
        mesh = find_mesh(args.meshes, name)
        if mesh is None:
            print(f"| {name} | missing | | | | | | | | | | |")
            continue
        d = convert(args, mesh, ["--domain", "decompose"], "decompose")
        results.setdefault(name, {})["decompose"] = {k: v for k, v in d.items() if k != "report"} | {
            "levels": level_errors(d.get("report"))}
        if "error" in d:
            print(f"| {name} | | | | | | | | | | | {d['error']} |")
            continue
        r, t = d["report"], d["t"]
        dec_faces = get(r, "base", "decompose", "decomposition_faces", default=get(r, "input", "faces"))
        total = (t["total"] or 0) - (t["errors"] or 0)
        print(f"| {name} | {get(r, 'input', 'faces')} | {dec_faces} | {get(r, 'base', 'faces')} | {t['param']:.3f} | "
              f"{t['decomposition']:.3f} | {t['base']:.3f} | {t['resample']:.3f} | {t['analysis']:.3f} | {total:.3f} | "
              f"{d['wall']:.2f} | {d['rss_mib']:.0f} |")
    print("\nPer-level limit-surface error (% of the bounding-box diagonal; PSNR from the symmetric RMS):\n")
    print("| mesh | level | faces | mean → input | RMS → input | mean input → | RMS input → | Hausdorff | PSNR dB |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name in PAPER_SET:
        for row in get(results, name, "decompose", "levels", default=[]) or []:
            print(f"| {name} | " + " | ".join([str(row[0]), str(row[1])] + [pct(x) for x in row[2:7]]) +
                  f" | {row[7]:.1f} |")

    if "baseline" not in args.only:
        return
    print("\n## Side by side: decomposition base vs QEM simplification at the same base size (finest level)\n")
    print("| mesh | base faces | domain | base min angle ° | fitted level-0 min angle ° | valences (count) | guards | "
          "fallbacks | finest mean → input % | finest Hausdorff % | total s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name in PAPER_SET:
        mesh = find_mesh(args.meshes, name)
        dec = get(results, name, "decompose")
        if mesh is None or dec is None or "error" in dec:
            continue
        drep = json.load(open(os.path.join(args.out, f"{name}.decompose.json")))
        nbase = get(drep, "base", "faces")
        s = convert(args, mesh, ["--domain", "simplify", "--base-faces", str(nbase)], "simplify")
        results[name]["simplify"] = {k: v for k, v in s.items() if k != "report"} | {"levels": level_errors(s.get("report"))}
        for tag, rep, smr in (("decompose", drep, dec["smr"]), ("simplify", s.get("report"), s.get("smr"))):
            if rep is None:
                print(f"| {name} | | simplify | {s.get('error')} | | | | | | | |")
                continue
            q = base_quality(args, smr) or {}
            # The base's own smallest angle (level 0 of the .smr holds the fitted control points).
            q["base_min_angle_deg"] = get(rep, "base", "decompose", "base", "min_angle_deg",
                                          default=get(rep, "base", "simplify", "min_angle_deg"))
            results[name][tag]["base_quality"] = q
            lv = level_errors(rep)
            fin = lv[-1] if lv else None
            val = ", ".join(f"{k}:{v}" for k, v in q.get("valence", {}).items())
            bma = q.get("base_min_angle_deg")
            print(f"| {name} | {get(rep, 'base', 'faces')} | {tag} | {'—' if bma is None else f'{bma:.1f}'} | "
                  f"{q.get('min_angle_deg', float('nan')):.1f} | {val} | "
                  f"{get(rep, 'resample', 'guards', 'total')} | {get(rep, 'resample', 'fallbacks', 'total')} | "
                  f"{pct(fin[2] if fin else None)} | {pct(fin[6] if fin else None)} | {get(rep, 'seconds', 'total'):.2f} |")


def scaling(args, results):
    """Inputs of ~10k, ~75k (bunny00), ~300k and ~1.2M faces: resampled / Loop-refined bunny00."""
    bunny = find_mesh(args.meshes, "bunny00")
    os.makedirs(args.out, exist_ok=True)
    inputs = []
    # Larger inputs: the finest control mesh of bunny00 converted with its own faces as the base
    # (every vertex on the input surface): 1 step = 4x, 2 steps = 16x the faces.
    specs = [("bunny-10k", ["--domain", "simplify", "--base-faces", "2500", "--levels", "2"]),
             ("bunny00", None),
             ("bunny-300k", ["--domain", "simplify", "--base-faces", "75408", "--levels", "2"]),
             ("bunny-1.2M", ["--domain", "simplify", "--base-faces", "75408", "--levels", "3"])]
    for name, spec in specs:
        if spec is None:
            inputs.append((name, bunny))
            continue
        levels = int(spec[-1])
        if 75408 * 4 ** (levels - 1) > args.scaling_max and "75408" in spec:
            continue
        path = os.path.join(args.out, name + ".obj")
        if not os.path.exists(path):
            smr = os.path.join(args.out, name + ".input.smr")
            code, _, _, err = run([args.tool, "-q", "convert", bunny, "-o", smr, "--errors", "none"] + spec)
            if code != 0:
                print(f"scaling: cannot make {name}: {err}", file=sys.stderr)
                continue
            d = smr + ".levels"
            run([args.tool, "-q", "levels", smr, "-o", d])
            os.replace(os.path.join(d, f"level_{levels - 1}.obj"), path)
        inputs.append((name, path))
    print("\n## Scaling (default options, --errors none)\n")
    print("| input | faces | base faces | total s | peak MiB | µs per input face |")
    print("|---|---|---|---|---|---|")
    for name, path in inputs:
        runs = []
        for _ in range(1 if "1.2M" in name else args.runs):
            rep_path = os.path.join(args.out, name + ".scaling.json")
            code, sec, rss, err = run([args.tool, "-q", "convert", path, "-o", os.path.join(args.out, name + ".scaling.smr"),
                                       "--levels", str(args.levels), "--errors", "none", "--report", rep_path])
            if code != 0:
                runs = None
                print(f"| {name} | | | exit {code}: {' '.join(err)} | | |")
                break
            runs.append((sec, rss, json.load(open(rep_path))))
        if not runs:
            continue
        sec = median([r[0] for r in runs])
        rep = runs[-1][2]
        faces = get(rep, "input", "faces")
        results.setdefault("scaling", {})[name] = {"faces": faces, "seconds": sec, "rss_mib": max(r[1] for r in runs)}
        print(f"| {name} | {faces} | {get(rep, 'base', 'faces')} | {sec:.2f} | {max(r[1] for r in runs):.0f} | "
              f"{1e6 * sec / faces:.1f} |")


# The targets of docs/benchmarks.md, each with the doc's wording (checked to still be there, so
# the doc and the check cannot drift apart) and how it is measured from the scaling results.
TARGETS = [
    ("bunny00 → 6-level hierarchy end to end ≤ 2 s", "bunny00 wall s (--errors none)",
     lambda sc: get(sc, "bunny00", "seconds"), 2.0),
    ("1.2M-face input ≤ 30 s", "bunny-1.2M wall s", lambda sc: get(sc, "bunny-1.2M", "seconds"), 30.0),
    ("1.2M-face input ≤ 4 GB peak", "bunny-1.2M peak MiB", lambda sc: get(sc, "bunny-1.2M", "rss_mib"), 4096.0),
    ("time per face at 1M ≤ 1.5 × at 100k", "µs per face, 1.2M / bunny00 (75k)",
     lambda sc: per_face_ratio(sc, "bunny-1.2M", "bunny00"), 1.5),
]


def per_face_ratio(sc, big, small):
    try:
        return (sc[big]["seconds"] / sc[big]["faces"]) / (sc[small]["seconds"] / sc[small]["faces"])
    except (KeyError, TypeError, ZeroDivisionError):
        return None


def check_targets(results, docs):
    """Prints one line per target; returns the exit code (0 all met, 1 a miss, 2 unmeasured)."""
    text = open(docs, encoding="utf-8").read() if os.path.exists(docs) else ""
    code = 0
    print("\n## Check against the targets of " + docs + "\n")
    print("| target | measure | value | limit | |")
    print("|---|---|---|---|---|")
    for wording, measure, value_of, limit in TARGETS:
        value = value_of(results.get("scaling", {}))
        if wording not in text:
            verdict, code = "NOT IN THE DOC", max(code, 2)
        elif value is None:
            verdict, code = "NOT MEASURED", max(code, 2)
        elif value <= limit:
            verdict = "met"
        else:
            verdict, code = "MISSED", max(code, 1)
        shown = "—" if value is None else f"{value:.3g}"
        print(f"| {wording} | {measure} | {shown} | {limit:g} | {verdict} |")
    return code


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tool", default="build/tools/semireg")
    ap.add_argument("--meshes", default="data/meshes")
    ap.add_argument("--out", default="out/bench")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--levels", type=int, default=6)
    ap.add_argument("--only", default="paper,baseline,scaling")
    ap.add_argument("--scaling-max", type=int, default=1300000, help="largest scaling input (faces)")
    ap.add_argument("--check", action="store_true", help="compare with docs/benchmarks.md's targets, exit 1 on a miss")
    ap.add_argument("--from", dest="from_json", help="with --check: read the results from this bench.json")
    ap.add_argument("--docs", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "docs",
                                                   "benchmarks.md"))
    args = ap.parse_args()
    args.only = args.only.split(",")
    if args.check and args.from_json:
        with open(args.from_json) as f:
            sys.exit(check_targets(json.load(f), args.docs))
    results = {"machine": {"cpus": os.cpu_count(), "platform": platform.platform(),
                           "cpu": next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo")
                                        if l.startswith("model name")), "?")},
               "runs": args.runs, "levels": args.levels, "date": time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime())}
    print(f"# semireg benchmarks — {results['date']}, {results['machine']['cpus']} cores, "
          f"{results['machine']['cpu']}; medians of {args.runs} runs, L = {args.levels}")
    if "paper" in args.only:
        paper_and_baseline(args, results)
    if "scaling" in args.only:
        scaling(args, results)
    with open(os.path.join(args.out, "bench.json"), "w") as f:
        json.dump(results, f, indent=2, default=str)
    print(f"\n(JSON: {os.path.join(args.out, 'bench.json')})")
    if args.check:
        sys.exit(check_targets(results, args.docs))


if __name__ == "__main__":
    main()
