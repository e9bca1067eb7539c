#!/usr/bin/env python3
"""Plot of area_light_bench's CSV.

usage: plot_area_light.py DIR     (reads DIR/area_light_error.csv)

Writes DIR/area_light_error.png, log-log, one curve per light type (solid: the light
alone, dashed: with the occluder, soft shadows; dotted: area sampling everywhere, the
estimator before solid-angle sampling), one point per sample count, light at height 1:
  1  relative RMSE of the image against the exact one, against render time;
  2  largest relative pixel error, against render time;
  3  the relative RMSE split into noise (changes with the seed) and bias (does
     not), against the sample count, for the lights alone (renderer's sampling); a
     bias below a fifth of the noise is not resolved by two seeds and not drawn;
  4  near field: relative RMSE against render time with the light 0.1, 0.01 and
     0.001 above the plane (markers o, s, ^), renderer's sampling solid, area dotted.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = {"rectangle": "#1f77b4", "disk": "#d62728", "linear": "#2ca02c"}


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    out_dir = sys.argv[1]
    path = os.path.join(out_dir, "area_light_error.csv")
    if not os.path.exists(path):
        print(f"plot_area_light: {path} not found (run area_light_bench --out {out_dir})", file=sys.stderr)
        return 1
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        print(f"plot_area_light: {path} has no rows", file=sys.stderr)
        return 1

    def sampling(r):
        return r.get("sampling", "solid_angle")

    def height(r):
        return float(r.get("height", 1.0))

    curves = {}
    near = {}
    for r in rows:
        if height(r) == 1.0:
            curves.setdefault((r["light"], r["occluder"] == "1", sampling(r)), []).append(r)
        else:
            near.setdefault((r["light"], height(r), sampling(r)), []).append(r)
    for pts in list(curves.values()) + list(near.values()):
        pts.sort(key=lambda r: int(r["samples"]))

    first = rows[0]
    fig, axes = plt.subplots(1, 4, figsize=(22, 5.2))
    for (light, occluder, samp), pts in curves.items():
        if occluder and samp == "area":
            continue
        color = COLORS.get(light, None)
        style = ":" if samp == "area" else ("--" if occluder else "-")
        label = light + (" + occluder" if occluder else "") + (" (area sampling)" if samp == "area" else "")
        t = [float(r["seconds"]) * 1e3 for r in pts]
        axes[0].plot(t, [float(r["rel_rmse"]) for r in pts], style, marker="o", ms=4, color=color, label=label)
        if samp == "area":
            continue
        axes[1].plot(t, [float(r["max_rel_err"]) for r in pts], style, marker="o", ms=4, color=color, label=label)
        if not occluder:
            s = [int(r["samples"]) for r in pts]
            axes[2].plot(s, [float(r["noise_rel_rmse"]) for r in pts], "-", marker="o", ms=4, color=color,
                         label=f"{light}: noise")
            # Two seeds resolve a bias only well above the noise of the noise estimate:
            # smaller ones are left out (the gaps of the dotted line).
            bias = [float(r["bias_rel_rmse"]) for r in pts]
            noise = [float(r["noise_rel_rmse"]) for r in pts]
            axes[2].plot(s, [b if b > 0.2 * n else float("nan") for b, n in zip(bias, noise)], ":", marker="x",
                         ms=6, color=color, label=f"{light}: bias")
    markers = {0.1: "o", 0.01: "s", 0.001: "^"}
    for (light, h, samp), pts in sorted(near.items()):
        t = [float(r["seconds"]) * 1e3 for r in pts]
        axes[3].plot(t, [float(r["rel_rmse"]) for r in pts], ":" if samp == "area" else "-",
                     marker=markers.get(h, "o"), ms=4, color=COLORS.get(light, None),
                     label=f"{light} h={h:g}" + (" (area)" if samp == "area" else ""))
    # Sample counts along the first curve.
    key = ("rectangle", False, "solid_angle") if ("rectangle", False, "solid_angle") in curves else next(iter(curves))
    for r in curves[key]:
        axes[0].annotate(r["samples"], (float(r["seconds"]) * 1e3, float(r["rel_rmse"])), textcoords="offset points",
                         xytext=(4, 4), fontsize=7, color="0.3")

    axes[0].set_ylabel("relative RMSE (RMSE / mean luminance)")
    axes[1].set_ylabel("max relative pixel error (pixels > 1% of peak)")
    for ax in axes[:2]:
        ax.set_xlabel(f"render time, ms ({first['isa']} W={first['packet_width']}, one thread)")
    axes[2].set_xlabel("samples per shading point")
    axes[2].set_ylabel("relative RMSE part")
    axes[3].set_xlabel("render time, ms (near field)")
    axes[3].set_ylabel("relative RMSE")
    for ax in axes:
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    axes[2].set_xscale("log", base=2)
    fig.suptitle(f"Area lights: error against run time, {first['width']}x{first.get('height_px', first.get('height'))} Lambertian plane, "
                 "exact references (samples 1..256)")
    fig.tight_layout()
    png = os.path.join(out_dir, "area_light_error.png")
    fig.savefig(png, dpi=110)
    print(f"wrote {png}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
