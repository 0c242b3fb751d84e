#!/usr/bin/env python3
"""Speed of `semireg convert MESH --levels L` for two builds in the same run (issue 11: "no
slower"): the runs alternate old, new, old, new, ... so both see the same machine state; prints
the wall-clock and CPU (user + system of the child) seconds of every run and their medians.

  python3 bench/fold_speed.py --old OLD_TOOL --new build/tools/semireg [--runs 5]
      [--mesh data/meshes/bunny00.off] [--levels 6] [--out out/speed] [-- extra convert args]
"""
import argparse
import os
import resource
import statistics
import subprocess
import sys
import time


def one(tool, mesh, levels, out, extra):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.time()
    r = subprocess.run([tool, "-q", "convert", mesh, "--levels", str(levels), "-o", out] + extra,
                       capture_output=True, text=True)
    wall = time.time() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode != 0:
        sys.exit(f"{tool}: exit {r.returncode}: {r.stderr.strip()[:300]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1:]
    p = argparse.ArgumentParser()
    p.add_argument("--old", required=True)
    p.add_argument("--new", required=True)
    p.add_argument("--runs", type=int, default=5)
    p.add_argument("--mesh", default="data/meshes/bunny00.off")
    p.add_argument("--levels", type=int, default=6)
    p.add_argument("--out", default="out/speed")
    a = p.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    res = {"old": [], "new": []}
    for k in range(a.runs):
        for name in ("old", "new"):
            tool = a.old if name == "old" else a.new
            w, c = one(tool, a.mesh, a.levels, os.path.join(a.out, name + ".smr"), extra)
            res[name].append((w, c))
            print(f"run {k + 1} {name}: wall {w:.2f} s, cpu {c:.2f} s, load "
                  f"{os.getloadavg()[0]:.1f}", flush=True)
    for name in ("old", "new"):
        ws = [x[0] for x in res[name]]
        cs = [x[1] for x in res[name]]
        print(f"{name}: median wall {statistics.median(ws):.2f} s, median cpu "
              f"{statistics.median(cs):.2f} s ({a.runs} runs)")


if __name__ == "__main__":
    main()
