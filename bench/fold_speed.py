#!/usr/bin/env python3
"""Speed of `semireg convert MESH --levels L` for two builds in the same run (issue 11: "no
slower"): the runs alternate old, new, old, new, ... so both see the same machine state; prints
every run's wall-clock, CPU user and system seconds of the child (and its instruction count where
`perf stat` can count them: --perf), then a markdown table of the medians, old -> new, and
whether the two builds wrote byte-identical .smr files.

  python3 bench/fold_speed.py --old OLD_TOOL --new build/tools/semireg [--runs 5]
      [--mesh data/meshes/bunny00.off] [--levels 6] [--out out/speed] [--perf]
      [-- extra convert args]

CPU user time is the figure to compare on a shared machine (wall time moves with the load);
the load average is printed with every run.
"""
import argparse
import filecmp
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time


def instructions(perf_file):
    """The `instructions` count of a `perf stat -x,` output file, or None if not supported."""
    try:
        with open(perf_file) as f:
            for line in f:
                fields = line.strip().split(",")
                if len(fields) > 2 and fields[2].startswith("instructions"):
                    return float(fields[0]) if fields[0].replace(".", "").isdigit() else None
    except OSError:
        pass
    return None


def one(tool, mesh, levels, out, extra, perf):
    cmd = [tool, "-q", "convert", mesh, "--levels", str(levels), "-o", out] + extra
    perf_file = None
    if perf:
        fd, perf_file = tempfile.mkstemp(suffix=".perf")
        os.close(fd)
        cmd = ["perf", "stat", "-e", "instructions", "-x,", "-o", perf_file] + cmd
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.time()
    r = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.time() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode != 0:
        sys.exit(f"{tool}: exit {r.returncode}: {r.stderr.strip()[:300]}")
    ins = None
    if perf_file:
        ins = instructions(perf_file)
        os.remove(perf_file)
    return {"wall": wall, "user": after.ru_utime - before.ru_utime,
            "sys": after.ru_stime - before.ru_stime, "instructions": ins}


def median_of(runs, key):
    xs = [r[key] for r in runs if r[key] is not None]
    return statistics.median(xs) if xs else None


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
    p.add_argument("--perf", action="store_true", help="also count instructions (perf stat)")
    a = p.parse_args(argv)
    if a.perf and not shutil.which("perf"):
        sys.exit("--perf: no perf on PATH")
    os.makedirs(a.out, exist_ok=True)
    res = {"old": [], "new": []}
    for k in range(a.runs):
        for name in ("old", "new"):
            tool = a.old if name == "old" else a.new
            r = one(tool, a.mesh, a.levels, os.path.join(a.out, name + ".smr"), extra, a.perf)
            res[name].append(r)
            ins = f", {r['instructions'] / 1e9:.3f} G instructions" if r["instructions"] else ""
            print(f"run {k + 1} {name}: wall {r['wall']:.2f} s, user {r['user']:.2f} s, "
                  f"sys {r['sys']:.2f} s{ins}, load {os.getloadavg()[0]:.1f}", flush=True)
    for name in ("old", "new"):
        print(f"{name}: median wall {median_of(res[name], 'wall'):.2f} s, median cpu "
              f"{statistics.median(r['user'] + r['sys'] for r in res[name]):.2f} s "
              f"({a.runs} runs)")
    print(f"\n`convert {os.path.basename(a.mesh)} --levels {a.levels}"
          f"{' ' + ' '.join(extra) if extra else ''}`, medians of {a.runs} alternated runs\n")
    print("| measure | old | new | change |")
    print("|---|---|---|---|")
    rows = [("CPU user (s)", "user", 1.0, "{:.2f}"), ("CPU system (s)", "sys", 1.0, "{:.2f}"),
            ("wall (s)", "wall", 1.0, "{:.2f}"), ("instructions (G)", "instructions", 1e-9,
                                                   "{:.3f}")]
    for label, key, scale, fmt in rows:
        o, n = median_of(res["old"], key), median_of(res["new"], key)
        if o is None or n is None:
            if key == "instructions" and a.perf:
                print(f"| {label} | not counted | not counted | (perf: not supported here) |")
            continue
        change = f"{100.0 * (n - o) / o:+.1f} %" if o > 0 else ""
        print(f"| {label} | {fmt.format(o * scale)} | {fmt.format(n * scale)} | {change} |")
    same = filecmp.cmp(os.path.join(a.out, "old.smr"), os.path.join(a.out, "new.smr"),
                       shallow=False)
    print(f"\n.smr of the last runs: {'byte-identical' if same else 'DIFFERENT'}")


if __name__ == "__main__":
    main()
