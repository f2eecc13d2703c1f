#!/usr/bin/env python3
"""Plot the time per point against n from a CSV written by p3dt_benchmark.

    python3 benchmark/plot.py [--csv benchmark/results/results.csv]
                              [--out doc/benchmark_time_per_point.png] [--set uniform]

One line per code of the range-insertion mode (p3dt, CGAL's periodic triangulation in both
insertion modes, CGAL's DT3 of R^3), log-scaled n, time per point in microseconds.
Needs matplotlib (Debian: python3-matplotlib; or pip install matplotlib).
"""

import argparse
import csv
import os
import sys

CODES = [
    ("p3dt", "p3dt (range insert)", "tab:blue", "o"),
    ("cgal_periodic", "CGAL Periodic_3_DT_3 (range, is_large_point_set=false)", "tab:orange", "s"),
    ("cgal_periodic_large", "CGAL Periodic_3_DT_3 (range, is_large_point_set=true)", "tab:red", "^"),
    ("cgal_dt3", "CGAL Delaunay_triangulation_3 in R^3 (range)", "tab:gray", "D"),
]


def read_rows(path):
    with open(path, newline="") as f:
        lines = [line for line in f if line.strip() and not line.startswith("#")]
    comments = []
    with open(path) as f:
        comments = [line[2:].strip() for line in f if line.startswith("# ")]
    return list(csv.DictReader(lines)), comments


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.dirname(here)
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--csv", default=os.path.join(here, "results", "results.csv"))
    ap.add_argument("--out", default=os.path.join(root, "doc", "benchmark_time_per_point.png"))
    ap.add_argument("--set", default="uniform", help="point set to plot (default: uniform)")
    args = ap.parse_args()

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        sys.exit("plot.py needs matplotlib: apt-get install python3-matplotlib, or pip install matplotlib")

    rows, comments = read_rows(args.csv)
    machine = {}
    for c in comments:
        key, _, value = c.partition(": ")
        machine.setdefault(key, value)

    fig, ax = plt.subplots(figsize=(8, 5))
    plotted = 0
    for code, label, color, marker in CODES:
        pts = sorted(
            (int(r["n"]), float(r["us_per_point"]))
            for r in rows
            if r["mode"] == "range" and r["set"] == args.set and r["code"] == code
            and r["status"] == "ok" and r["us_per_point"]
        )
        if not pts:
            continue
        ax.plot([p[0] for p in pts], [p[1] for p in pts], marker=marker, color=color, label=label)
        plotted += 1
    if not plotted:
        sys.exit(f"plot.py: no range rows for the set '{args.set}' in {args.csv}")

    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("n (points)")
    ax.set_ylabel("time per point (µs), whole insert(first, last) call")
    ax.set_title(f"Periodic Delaunay triangulation, {args.set} points")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    caption = ", ".join(
        v for v in (machine.get("cpu"), machine.get("compiler"), "CGAL " + machine.get("cgal", "?"),
                    machine.get("flags"), machine.get("p3dt revision")) if v
    )
    fig.text(0.01, 0.01, caption, fontsize=6, color="0.4")
    fig.tight_layout(rect=(0, 0.03, 1, 1))
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
