#!/usr/bin/env python3
"""Plots of ray_bench's CSVs.

usage: plot_rays.py DIR     (reads DIR/rays.csv and DIR/build.csv)

Writes DIR/rays.png: Mrays/s as grouped bars, one subplot per scene (rows) and ray
kind (columns), x = packet width, one bar per engine; the left panel is single thread,
the right panel all threads. And DIR/build.png: bunny build time and bytes per
triangle, coray vs Embree, and the top-level rebuild after moving one instance.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ENGINE_COLORS = {
    "coray": "#1f77b4",
    "coray-stream": "#17becf",
    "coray-packets": "#2ca02c",
    "embree": "#ff7f0e",
    "embree-flat": "#b0b0b0",
}
LANE = {"coray-stream": "coray", "coray-packets": "coray"}
SCENE_ORDER = ["bunny", "bunny64", "bunny16ring"]
KIND_ORDER = ["primary", "shadow", "incoherent"]


def read_csv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def ordered(values, preferred):
    values = list(dict.fromkeys(values))
    return [v for v in preferred if v in values] + [v for v in values if v not in preferred]


def width_slot(row):
    """x position label of a row: packet width, or 'stream'."""
    if row["engine"] == "coray-stream":
        return "stream"
    if row["engine"] == "coray-packets":
        return "packets"
    w = row["width"]
    if w == "16" and row["engine"] == "coray" and row.get("isa", "") not in ("", "avx512"):
        return "16"  # 2x8 on AVX2; noted in the title
    return w


def machine_line(out_dir):
    path = os.path.join(out_dir, "machine.txt")
    if not os.path.exists(path):
        return ""
    info = {}
    with open(path) as f:
        for line in f:
            if ":" in line:
                k, v = line.split(":", 1)
                info[k.strip()] = v.strip()
    return "{} ({} threads), {}, image {}, {}".format(
        info.get("cpu", "?"), info.get("threads", "?"), info.get("date", "?"), info.get("image", "?"),
        "QUICK run" if info.get("quick") == "1" else "full run")


def plot_rays(out_dir, rows):
    rows = [r for r in rows if not r.get("error")]
    if not rows:
        print("plot_rays: no successful rows in rays.csv; rays.png not written")
        return
    scenes = ordered([r["scene"] for r in rows], SCENE_ORDER)
    kinds = ordered([r["ray_kind"] for r in rows], KIND_ORDER)
    engines = ordered([r["engine"] for r in rows], list(ENGINE_COLORS))
    slots = ["1", "4", "8", "16", "packets", "stream"]
    threads = sorted({int(r["threads"]) for r in rows})
    panels = [threads[0]] + ([threads[-1]] if len(threads) > 1 else [])
    avx512 = any(r["engine"] == "coray" and r["width"] == "16" and r.get("isa") == "avx512" for r in rows)

    fig = plt.figure(figsize=(8 * len(panels), 3.2 * len(scenes) + 1.2), layout="constrained")
    subfigs = fig.subfigures(1, len(panels), squeeze=False)[0]
    for subfig, nthreads in zip(subfigs, panels):
        subfig.suptitle("single thread" if nthreads == 1 else "all threads ({})".format(nthreads), fontsize=13)
        axes = subfig.subplots(len(scenes), len(kinds), squeeze=False)
        for i, scene in enumerate(scenes):
            for j, kind in enumerate(kinds):
                ax = axes[i][j]
                sel = [r for r in rows if r["scene"] == scene and r["ray_kind"] == kind and int(r["threads"]) == nthreads]
                present = [e for e in engines if any(r["engine"] == e for r in sel)]
                # coray, coray-packets and coray-stream share a lane: each has its own slots.
                lanes = list(dict.fromkeys(LANE.get(e, e) for e in present))
                bar_w = 0.8 / max(len(lanes), 1)
                x = np.arange(len(slots))
                for engine in present:
                    k = lanes.index(LANE.get(engine, engine))
                    vals = []
                    for s in slots:
                        m = [float(r["mrays_per_s"]) for r in sel if r["engine"] == engine and width_slot(r) == s]
                        vals.append(m[0] if m else np.nan)
                    ax.bar(x - 0.4 + bar_w * (k + 0.5), vals, bar_w, label=engine,
                           color=ENGINE_COLORS.get(engine, None))
                ax.set_xticks(x)
                ax.set_xticklabels(["1", "4", "8", "16" if avx512 else "16\n(2x8)", "16 x 4\nfrustum", "stream"], fontsize=8)
                ax.set_title("{} / {}".format(scene, kind), fontsize=10)
                if j == 0:
                    ax.set_ylabel("Mrays/s")
                ax.grid(axis="y", alpha=0.3)
        handles = [plt.Rectangle((0, 0), 1, 1, color=ENGINE_COLORS.get(e, "k")) for e in engines]
        subfig.legend(handles, engines, loc="outside lower center", ncol=len(engines), fontsize=9)
    fig.suptitle("ray_bench: Mrays/s by packet width and engine — " + machine_line(out_dir), fontsize=11)
    path = os.path.join(out_dir, "rays.png")
    fig.savefig(path, dpi=90)
    plt.close(fig)
    print("plot_rays: wrote", path)


def plot_build(out_dir, rows):
    rows = [r for r in rows if not r.get("note", "").startswith("error")]
    mesh = [r for r in rows if r["item"] == "mesh_build"]
    top = [r for r in rows if r["item"] == "top_rebuild_move_one"]
    if not mesh and not top:
        print("plot_rays: no build rows; build.png not written")
        return
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5), layout="constrained")

    engines = ordered([r["engine"] for r in mesh], ["coray", "embree"])
    threads = sorted({int(r["threads"]) for r in mesh})
    x = np.arange(len(threads))
    bar_w = 0.8 / max(len(engines), 1)
    for k, engine in enumerate(engines):
        vals = []
        for t in threads:
            m = [float(r["seconds"]) * 1e3 for r in mesh if r["engine"] == engine and int(r["threads"]) == t]
            vals.append(m[0] if m else np.nan)
        bars = axes[0].bar(x - 0.4 + bar_w * (k + 0.5), vals, bar_w, label=engine, color=ENGINE_COLORS.get(engine))
        axes[0].bar_label(bars, fmt="%.1f", fontsize=8)
    axes[0].set_xticks(x)
    axes[0].set_xticklabels(["{} thread{}".format(t, "" if t == 1 else "s") for t in threads])
    axes[0].set_ylabel("ms")
    axes[0].set_title("bunny geometry build (best of N)")
    axes[0].legend()

    per_tri = {}
    for r in mesh:
        if float(r["bytes_per_triangle"]) > 0:
            per_tri.setdefault(r["engine"], float(r["bytes_per_triangle"]))
    names = ordered(list(per_tri), ["coray", "embree"])
    bars = axes[1].bar(names, [per_tri[n] for n in names], color=[ENGINE_COLORS.get(n) for n in names])
    axes[1].bar_label(bars, fmt="%.1f", fontsize=8)
    axes[1].set_ylabel("bytes / triangle")
    axes[1].set_title("bunny acceleration data\n(coray: byte_size; Embree: memory allocated by the commit)",
                      fontsize=10)

    names = ordered([r["engine"] for r in top], ["coray", "embree"])
    vals = [float([r for r in top if r["engine"] == n][0]["seconds"]) * 1e3 for n in names]
    bars = axes[2].bar(names, vals, color=[ENGINE_COLORS.get(n) for n in names])
    axes[2].bar_label(bars, fmt="%.3f", fontsize=8)
    axes[2].set_ylabel("ms")
    axes[2].set_title("bunny64: move one instance, recommit\n(top level only; best of N)", fontsize=10)
    fig.suptitle("ray_bench build — " + machine_line(out_dir), fontsize=11)
    path = os.path.join(out_dir, "build.png")
    fig.savefig(path, dpi=90)
    plt.close(fig)
    print("plot_rays: wrote", path)


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    out_dir = sys.argv[1]
    rays = read_csv(os.path.join(out_dir, "rays.csv"))
    build = read_csv(os.path.join(out_dir, "build.csv"))
    if not rays and not build:
        print("plot_rays: no rays.csv or build.csv in", out_dir)
        return 1
    plot_rays(out_dir, rays)
    plot_build(out_dir, build)
    return 0


if __name__ == "__main__":
    sys.exit(main())
