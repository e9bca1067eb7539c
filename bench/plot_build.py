#!/usr/bin/env python3
"""Plot of build_bench's CSV.

usage: plot_build.py DIR     (reads DIR/build_scale.csv)

Writes DIR/build_scale.png, log-log, build seconds against triangles over the bumpy
spheres: one colour per engine and level (coray low, medium, high; Embree medium),
solid for one thread, dashed for all threads; and, right, bytes per triangle.
"""
import csv
import os
import sys
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = {"coray/low": "#2ca02c", "coray/medium": "#1f77b4", "coray/high": "#9467bd", "embree/medium": "#d62728"}


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    out_dir = sys.argv[1]
    path = os.path.join(out_dir, "build_scale.csv")
    if not os.path.exists(path):
        print(f"plot_build: {path} not found (run build_bench --out {out_dir})", file=sys.stderr)
        return 1
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["mesh"] == "sphere"]
    if not rows:
        print(f"plot_build: {path} has no sphere rows", file=sys.stderr)
        return 1
    threads = sorted({int(r["threads"]) for r in rows})
    series = defaultdict(list)  # (engine/level, threads) -> [(N, seconds, bytes)]
    for r in rows:
        key = (f"{r['engine']}/{r['quality']}", int(r["threads"]))
        series[key].append((int(r["triangles"]), float(r["seconds"]), float(r["bytes_per_triangle"])))
    fig, (left, right) = plt.subplots(1, 2, figsize=(12, 5))
    for (name, thr), points in sorted(series.items()):
        points.sort()
        n = [p[0] for p in points]
        style = "-" if thr == threads[0] else "--"
        left.plot(n, [p[1] for p in points], style, marker="o", color=COLORS.get(name, "black"),
                  label=f"{name}, {thr} thread{'s' if thr > 1 else ''}")
        if thr == threads[0]:
            right.plot(n, [p[2] for p in points], marker="o", color=COLORS.get(name, "black"), label=name)
    left.set_xscale("log")
    left.set_yscale("log")
    left.set_xlabel("triangles")
    left.set_ylabel("build seconds")
    left.set_title("kd-tree build (coray) and BVH build (Embree)")
    left.grid(True, which="both", alpha=0.3)
    left.legend(fontsize=8)
    right.set_xscale("log")
    right.set_xlabel("triangles")
    right.set_ylabel("bytes per triangle")
    right.set_title("memory: records and tree (coray), commit's allocations (Embree)")
    right.grid(True, which="both", alpha=0.3)
    right.legend(fontsize=8)
    fig.tight_layout()
    out = os.path.join(out_dir, "build_scale.png")
    fig.savefig(out, dpi=110)
    print(f"plot_build: wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
