#!/usr/bin/env python3
"""Which catalog meshes fall back, and why (issue 12): `semireg decompose --report` on every mesh.

For each file in data/meshes (or the given ones) it runs the decomposition under a timeout and
reads the JSON report: the exit code (and error line), the sharp edges found, the crease patches,
the base's crease edges, the sharp edges that no base crease follows, and every fallback warning
(`creases.not-aligned`: the regions split along the sharp curves failed and the base carries no
creases; `zoom.not-applied`; `param.fallback`). It prints a markdown table and the totals.

  python3 bench/crease_sweep.py [--tool build/tools/semireg] [--timeout 60] [--out T.md]
                                [--json R.json] [MESH ...] [-- extra decompose options]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
FALLBACKS = ("creases.not-aligned", "zoom.not-applied", "param.fallback", "creases.unaligned")


def warning_codes(warnings):
    """(code, message) of every report warning ({"code", "message"} objects)."""
    return [(w.get("code", ""), w.get("message", "")) for w in warnings if isinstance(w, dict)]


def run_one(tool, mesh, timeout, extra, work):
    report = os.path.join(work, "report.json")
    if os.path.exists(report):
        os.remove(report)
    cmd = [tool, "decompose", mesh, "-o", os.path.join(work, "base.obj"), "--report", report, "-q"]
    t0 = time.time()
    try:
        p = subprocess.run(cmd + extra, capture_output=True, text=True, timeout=timeout)
        rc, err = p.returncode, p.stderr
    except subprocess.TimeoutExpired:
        rc, err = 124, ""
    row = {"mesh": os.path.basename(mesh), "rc": rc, "seconds": round(time.time() - t0, 2),
           "error": "", "fallbacks": [], "sharp": "-", "patches": "-", "base_creases": "-",
           "unaligned": "-", "base_faces": "-"}
    if rc != 0:
        lines = [ln for ln in err.splitlines() if "error" in ln]
        row["error"] = "timeout" if rc == 124 else (lines[0] if lines else err.strip()[:150])
    if os.path.exists(report):
        with open(report) as fh:
            rep = json.load(fh)
        c = rep.get("stages", {}).get("creases", {})
        row.update(sharp=c.get("num_sharp_edges", "-"), patches=c.get("num_patches", "-"),
                   base_creases=c.get("num_base_creases", "-"),
                   unaligned=c.get("num_unaligned_edges", "-"),
                   base_faces=rep.get("base", {}).get("num_faces", "-"))
        row["fallbacks"] = [(k, w) for k, w in warning_codes(rep.get("warnings", []))
                            if k in FALLBACKS]
    return row


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        extra = argv[argv.index("--") + 1:]
        argv = argv[:argv.index("--")]
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tool", default=os.path.join(HERE, "build", "tools", "semireg"))
    ap.add_argument("--timeout", type=float, default=60)
    ap.add_argument("--out", default="-")
    ap.add_argument("--json", default="")
    ap.add_argument("meshes", nargs="*")
    a = ap.parse_args(argv)
    meshes = a.meshes or [os.path.join(HERE, "data", "meshes", n)
                          for n in sorted(os.listdir(os.path.join(HERE, "data", "meshes")))]
    rows = []
    with tempfile.TemporaryDirectory() as work:
        for m in meshes:
            rows.append(run_one(a.tool, m, a.timeout, extra, work))
            print(rows[-1]["mesh"], rows[-1]["rc"], [k for k, _ in rows[-1]["fallbacks"]],
                  file=sys.stderr, flush=True)
    lines = ["| mesh | exit | base faces | sharp edges | patches | base creases | unaligned sharp "
             "edges | fallbacks / error | s |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        why = "; ".join(w.replace("|", "/")[:220] for _, w in r["fallbacks"]) or r["error"][:220]
        lines.append("| %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
            r["mesh"], r["rc"], r["base_faces"], r["sharp"], r["patches"], r["base_creases"],
            r["unaligned"], why, r["seconds"]))
    ok = sum(r["rc"] == 0 for r in rows)
    counts = {}
    for r in rows:
        for k, _ in r["fallbacks"]:
            counts[k] = counts.get(k, 0) + 1
    lines.append("")
    lines.append("%d files, %d decompose, %d fail; fallback warnings: %s" % (
        len(rows), ok, len(rows) - ok,
        ", ".join("%s %d" % (k, counts[k]) for k in sorted(counts)) or "none"))
    text = "\n".join(lines) + "\n"
    if a.out == "-":
        sys.stdout.write(text)
    else:
        with open(a.out, "w") as fh:
            fh.write(text)
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(rows, fh, indent=1)


if __name__ == "__main__":
    main()
