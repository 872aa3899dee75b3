#!/usr/bin/env python3
"""Medians over back-to-back runs of bench_engines (docs/performance.md).

Usage: tools/bench_summary.py RUN1 RUN2 RUN3 [--engine simbody]

Each RUN is what one run of ./build/bin/bench_engines printed (its console output), or its
--benchmark_out=FILE --benchmark_out_format=json file. Prints, per model and scenario, the
median over the runs of: MuJoCo's interleaved p50 (us), the engine's p50 (us), x MuJoCo (the
ratio measured in the same moments) with its range over the runs, and the engine's p99.9 against
the MuJoCo row's p99.9 of the same run (us). A Markdown table, so it goes into the docs as is.
"""
import argparse
import json
import re
import statistics
import sys

NAME = re.compile(r"^BM_Cycle/(?P<model>[^/]+)/(?P<scenario>[^/]+)/(?P<engine>[^/]+)/")
# Google Benchmark's console prints counters with SI suffixes (4.15213k = 4152.13).
COUNTER = re.compile(r"(\w+)=([-+0-9.eE]+|inf|nan)([kMGmun]?)\b")
SCALE = {"": 1.0, "k": 1e3, "M": 1e6, "G": 1e9, "m": 1e-3, "u": 1e-6, "n": 1e-9}


def read_run(path):
    """{(model, scenario, engine): {counter: value}} of one run."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    rows = {}
    if text.lstrip().startswith("{"):
        for b in json.loads(text).get("benchmarks", []):
            m = NAME.match(b.get("name", ""))
            if m:
                rows[(m["model"], m["scenario"], m["engine"])] = {
                    k: float(v) for k, v in b.items() if isinstance(v, (int, float))}
        return rows
    for line in text.splitlines():
        m = NAME.match(line)
        if m:
            rows[(m["model"], m["scenario"], m["engine"])] = {
                k: float(v) * SCALE[unit] for k, v, unit in COUNTER.findall(line)}
    return rows


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+", help="bench_engines outputs (console text or JSON)")
    p.add_argument("--engine", default="simbody", help="engine column (default: simbody)")
    a = p.parse_args()
    runs = [read_run(r) for r in a.runs]
    for path, run in zip(a.runs, runs):
        if not run:
            sys.exit(f"bench_summary: {path}: no BM_Cycle rows (is it bench_engines' output?)")
    keys = sorted({(m, s) for run in runs for (m, s, e) in run if e == a.engine})
    if not keys:
        sys.exit(f"bench_summary: no rows of engine '{a.engine}' in any run")

    def med(values):
        return statistics.median(values) if values else float("nan")

    print(f"| model | scenario | MuJoCo p50 | {a.engine} p50 | x MuJoCo (median) | range over "
          f"{len(runs)} runs | {a.engine} p99.9 | MuJoCo p99.9 |")
    print("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    worst = 0.0
    for model, scenario in keys:
        rows = [run.get((model, scenario, a.engine)) for run in runs]
        rows = [r for r in rows if r]
        mj = [run.get((model, scenario, "mujoco")) for run in runs]
        mj = [r for r in mj if r]
        ratio = [r["x_mujoco"] for r in rows if "x_mujoco" in r]
        x = med(ratio)
        worst = max(worst, x)
        print(f"| {model} | {scenario} | {med([r['mujoco_p50_us'] for r in rows]):.2f} | "
              f"{med([r['p50_us'] for r in rows]):.2f} | **{x:.2f}x** | "
              f"{min(ratio):.2f}-{max(ratio):.2f} | {med([r['p999_us'] for r in rows]):.1f} | "
              f"{med([r['p999_us'] for r in mj]):.1f} |")
    print(f"\nworst median x MuJoCo: {worst:.2f}")


if __name__ == "__main__":
    main()
