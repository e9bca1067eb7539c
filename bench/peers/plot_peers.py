#!/usr/bin/env python3
"""Plots of peer_bench.py's results.

usage: plot_peers.py DIR     (reads DIR/peer_error.csv, writes DIR/peer_error.png)

peer_error.png: the relative error against render time, log-log, one panel per scene
(columns) and error measure (rows: rel_rmse_corrected, rel_rmse_clamped), a colour
per renderer, its settings marked: lines for coray's uniform spp, POV-Ray's +A
thresholds at +R2 and at +R3, Cycles' sample counts; squares for coray's adaptive
modes and POV-Ray without anti-aliasing. peer_bench.py
also calls references() for peer_refs.png: each renderer's reference, tone mapped
alike, a row per scene.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"coray": "#1f77b4", "povray": "#d62728", "cycles": "#2ca02c"}
LABELS = {"coray": "coray", "povray": "POV-Ray 3.7 (+AM2)", "cycles": "Cycles (CPU)"}


def _short(setting):
    return setting.replace(" samples", "").replace("uniform ", "").replace("adaptive_high", "ad.hi") \
        .replace("adaptive", "ad.").replace(" +R", "/R").replace("+A", "")


METRICS = (("rel_rmse_corrected", "RMSE / mean, against its own reference"),
           ("rel_rmse_clamped", "the same, pixels clamped at 10 x mean"))


def plot(csv_path, png_path):
    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    if not scenes:
        return
    metrics = [m for m in METRICS if m[0] in rows[0]]
    fig, axes = plt.subplots(len(metrics), len(scenes), figsize=(5.5 * len(scenes), 4.5 * len(metrics)),
                             squeeze=False)
    for row, (metric, label) in enumerate(metrics):
        for ax, scene in zip(axes[row], scenes):
            _panel(ax, rows, scene, metric, label)
    fig.tight_layout()
    fig.savefig(png_path, dpi=120)
    plt.close(fig)
    print("wrote", png_path)


def _family(row):
    """Settings drawn as one line: coray's uniform spp, POV-Ray's thresholds at one
    depth, Cycles' sample counts; the others (coray's adaptive modes, POV-Ray without
    AA) are single markers."""
    setting = row["setting"]
    if row["renderer"] == "coray":
        return "uniform" if setting.startswith("uniform") else setting
    if row["renderer"] == "povray":
        return setting.split()[-1] if setting.startswith("+A") else setting
    return "samples"


def _panel(ax, rows, scene, metric, label):
    for renderer in dict.fromkeys(r["renderer"] for r in rows):
        mine = [r for r in rows if r["scene"] == scene and r["renderer"] == renderer]
        labelled = False
        for family in dict.fromkeys(_family(r) for r in mine):
            series = sorted((r for r in mine if _family(r) == family), key=lambda r: float(r["seconds"]))
            t = [float(r["seconds"]) for r in series]
            e = [float(r[metric]) for r in series]
            ax.plot(t, e, "o-" if len(series) > 1 else "s", color=COLOURS.get(renderer), ms=4,
                    label=None if labelled else LABELS.get(renderer, renderer))
            labelled = True
            for r, x, y in zip(series, t, e):
                ax.annotate(_short(r["setting"]), (x, y), textcoords="offset points", xytext=(3, 3), fontsize=6,
                            color=COLOURS.get(renderer))
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("render time (s)")
    ax.set_ylabel(label)
    ax.set_title(scene)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)


def save_image(image, path):
    """A float HxWx3 image in [0, 1] as an 8-bit PNG."""
    plt.imsave(path, image)


def references(images, scenes, renderers, png_path):
    """images: {(scene, renderer): float HxWx3 in [0, 1]}."""
    if not images:
        return
    fig, axes = plt.subplots(len(scenes), len(renderers), figsize=(4 * len(renderers), 3.2 * len(scenes)),
                             squeeze=False)
    for i, scene in enumerate(scenes):
        for j, renderer in enumerate(renderers):
            ax = axes[i][j]
            ax.axis("off")
            if (scene, renderer) in images:
                ax.imshow(images[(scene, renderer)], interpolation="nearest")
                ax.set_title("%s: %s" % (scene, LABELS.get(renderer, renderer)), fontsize=9)
    fig.tight_layout()
    fig.savefig(png_path, dpi=130)
    plt.close(fig)
    print("wrote", png_path)


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        sys.exit(2)
    plot(os.path.join(sys.argv[1], "peer_error.csv"), os.path.join(sys.argv[1], "peer_error.png"))
