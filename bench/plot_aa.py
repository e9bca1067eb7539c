#!/usr/bin/env python3
"""Plot of aa_bench's CSV.

usage: plot_aa.py DIR     (reads DIR/aa_error.csv)

Writes DIR/aa_error.png, log-log, one panel per scene: the RMSE (relative to the
reference's mean level) against render time, uniform 1..25 spp as a line with the
spp marked, the two adaptive modes as labelled points with their shaded rays per
pixel.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    out_dir = sys.argv[1]
    with open(os.path.join(out_dir, "aa_error.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    scenes = sorted({r["scene"] for r in rows})
    fig, axes = plt.subplots(1, len(scenes), figsize=(6 * len(scenes), 4.5), squeeze=False)
    for ax, scene in zip(axes[0], scenes):
        mine = [r for r in rows if r["scene"] == scene]
        uniform = [r for r in mine if r["mode"] == "uniform"]
        ax.plot([float(r["seconds"]) for r in uniform], [float(r["rmse"]) for r in uniform], "o-",
                color="#1f77b4", label="uniform (spp)")
        for r in uniform:
            ax.annotate(r["spp"], (float(r["seconds"]), float(r["rmse"])), textcoords="offset points",
                        xytext=(4, 4), fontsize=8)
        for r, color in zip([r for r in mine if r["mode"] != "uniform"], ["#d62728", "#2ca02c"]):
            ax.plot(float(r["seconds"]), float(r["rmse"]), "s", color=color,
                    label="%s (%.2f shaded rays/px)" % (r["mode"], float(r["shaded_rays_per_pixel"])))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("render time, one thread (s)")
        ax.set_ylabel("RMSE / mean level (vs 256 spp)")
        ax.set_title(scene)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    path = os.path.join(out_dir, "aa_error.png")
    fig.savefig(path, dpi=120)
    print("wrote", path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
