#!/usr/bin/python3
"""Plots a HapticTwin trajectory CSV with gnuplot: one panel per joint, the joint limits (from the
JSON summary beside the CSV) as dashed lines, the periods at a limit marked.

Usage: tools/plot_trajectory.py run.csv [out.png]
Needs gnuplot (installed by tools/install-deps.sh). Uses Debian's /usr/bin/python3.
"""
import json
import os
import subprocess
import sys


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    csv = sys.argv[1]
    png = sys.argv[2] if len(sys.argv) > 2 else os.path.splitext(csv)[0] + ".png"
    summary_path = os.path.splitext(csv)[0] + ".json"
    with open(csv) as f:
        header = f.readline().strip().split(",")
    limits = {}
    if os.path.exists(summary_path):
        with open(summary_path) as f:
            for j in json.load(f)["joints"]:
                if "lower" in j:
                    limits[j["name"]] = (j["lower"], j["upper"])
    joints = [c[2:] for c in header if c.startswith("q_")]
    n = len(joints)
    lines = [
        "set terminal pngcairo size 1000,%d font ',9'" % (180 * n + 60),
        "set output '%s'" % png,
        "set datafile separator ','",
        "set multiplot layout %d,1 title '%s'" % (n, os.path.basename(csv)),
        "set grid",
        "set key off",
    ]
    for k, name in enumerate(joints):
        col = header.index("q_" + name) + 1
        lim_col = header.index("limit_" + name) + 1
        lines.append("set ylabel '%s'" % name.replace("_", "\\_"))
        lines.append("set xlabel '%s'" % ("t (s)" if k == n - 1 else ""))
        plots = ["'%s' using 1:%d with lines lw 1.5 lc rgb '#1f77b4'" % (csv, col),
                 "'%s' using 1:($%d != 0 ? $%d : 1/0) with points pt 7 ps 0.2 lc rgb '#d62728'"
                 % (csv, lim_col, col)]
        if name in limits:
            lo, hi = limits[name]
            plots.append("%.17g with lines dt 2 lc rgb 'black'" % lo)
            plots.append("%.17g with lines dt 2 lc rgb 'black'" % hi)
        lines.append("plot " + ", ".join(plots))
    lines.append("unset multiplot")
    subprocess.run(["gnuplot"], input="\n".join(lines), text=True, check=True)
    print("wrote", png)


if __name__ == "__main__":
    main()
