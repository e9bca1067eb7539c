#!/usr/bin/env python3
"""coray against POV-Ray (adaptive anti-aliasing, +AM2) and Blender's Cycles (CPU,
direct light): the time each needs to reach a relative error, on equivalent scenes,
each renderer against its own reference.

usage: peer_bench.py [--quick] --out DIR [--build DIR] [--tools DIR] [--threads N]
                     [--scenes edges,demo,room,cornell] [--renderers coray,povray,cycles]
       peer_bench.py --table-only --out DIR      (table and plot from DIR/peer_error.csv)

For each scene (the synthetic edge scene of aa_bench and scenes/demo.json at 512x384,
scenes/room.json at 256x192, scenes/cornell.json at 1024x768; --quick: 192x144, 128x96
and 256x192), coray's scene file is
flattened by the library's own loader (scene_flatten), exported to POV-Ray
(to_povray.py) and Cycles (to_blender.py), and each renderer renders a reference and
a ladder of qualities at the same size and thread count (default: every core):

  coray    `coray render` uniform 1/4/9/16/25/64/100 spp, adaptive, adaptive_high
           (render seed 3); references: two renders of 256 spp stratified (--quick:
           64) with render seeds 1 and 2, averaged
  POV-Ray  no AA, and +AM2 with +A 0.3/0.1/0.03 at +R2 and +R3, jitter on;
           reference +AM2 +A0.0 +R5 for the edges (every pixel split 16 x 16, 256
           samples), +R4 for the others (8 x 8; --quick: +R3)
  Cycles   1..128 samples (seed 3); references: two renders of 256 samples
           (--quick: 64) with seeds 1 and 2, averaged

Time: the render alone, wall clock, the best of up to 3 runs while they add up to less
than 2 s: coray's own CorayRenderStats.seconds, POV-Ray's "Trace Time", Cycles' status
times from "Sample 0/N" to "Finished" (scene loading, parsing, BVH builds are not
counted). Error: RMSE of the linear RGB (float images, read by image_to_npy) against
the reference, divided by the reference's mean. The coray and Cycles references carry
sampling noise: the variance of their average, from the two seeds' difference, is
subtracted from each squared error (rel_rmse_corrected; equal to rel_rmse for POV-Ray,
whose reference is taken as exact). Linear RMSE is dominated by a few pixels of lamps
and sky hundreds of times the mean, so rel_rmse_clamped repeats it with both images
clamped at 10 times the reference's mean. The table is printed for both.

Means: each peer's reference mean over coray's, as rendered and on a matte variant of
the scene (every Phong material's specular lobe removed, DIR/peers/SCENE/matte/; one
reference each): coray's normalized Phong lobe has no exact counterpart in the peers
(Cycles' GGX, POV-Ray's highlight without the cosine), so the first ratio carries the
lobe's conversion and the second the light transport alone.

Writes DIR/peer_error.csv, DIR/peer_error.png, DIR/peer_table.txt (the tables it
prints), DIR/peer_means.json (the means table's ratios), DIR/peer_refs.png (the
references, tone mapped alike; each one also as DIR/peers/SCENE/RENDERER_ref.png), DIR/peer_machine.txt, and the work files under
DIR/peers/SCENE/ (the ladder's images are deleted once measured). A peer whose
program is missing is skipped with a message; coray itself must run.
"""
import argparse
import csv
import json
import math
import os
import platform
import re
import shutil
import subprocess
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)

import edge_scene  # noqa: E402
import plot_peers  # noqa: E402
import to_povray  # noqa: E402

TARGETS = (0.1, 0.05, 0.02, 0.01, 0.005)   # relative errors of the "time to reach" table
EXPOSURE_MEAN = 0.18                       # peers' image mean (see to_povray.py: exposure)
CLAMP = 10.0                               # rel_rmse_clamped: images clamped at CLAMP x the reference mean
SHORT_RUN = 2.0                            # seconds: runs are repeated (best of) until they add up to this


class Failed(RuntimeError):
    pass


def run(cmd, cwd=None, timeout=1800):
    """Runs cmd; returns (stdout, stderr); raises Failed with the tail of its output."""
    try:
        p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise Failed("%s: timed out after %d s" % (" ".join(cmd[:3]), timeout)) from None
    if p.returncode != 0:
        raise Failed("%s: exit %d\n%s" % (" ".join(cmd), p.returncode, (p.stdout + p.stderr)[-2000:]))
    return p.stdout, p.stderr


class Images:
    """Float images through image_to_npy (EXR, HDR, PNG)."""

    def __init__(self, tools):
        self.exe = os.path.join(tools, "image_to_npy")

    def load(self, path, keep=True):
        """The image as float64 HxWx3; keep=False deletes the file after reading (the
        ladder's images: only the references are kept, some 3 MB each)."""
        run([self.exe, path])
        image = np.load(path + ".npy").astype(np.float64)
        os.remove(path + ".npy")
        if not keep:
            os.remove(path)
        return image


def rel_errors(image, ref, ref_noise=(0.0, 0.0)):
    """The errors of image against ref, relative to ref's mean: rel_rmse;
    rel_rmse_corrected, less the variance ref_noise[0] of a noisy reference; and
    rel_rmse_clamped, the corrected error with both images clamped at CLAMP times the
    reference's mean (ref_noise[1] the reference's variance so clamped). Linear RMSE is
    dominated by the few pixels of lamps, sky and their reflections, hundreds of times
    the mean; the clamped error is about what a display shows."""
    level = float(ref.mean())
    mse = float(np.mean((image - ref) ** 2))
    top = CLAMP * level
    mse_clamped = float(np.mean((np.minimum(image, top) - np.minimum(ref, top)) ** 2))
    return dict(rel_rmse=math.sqrt(mse) / level, rel_rmse_corrected=math.sqrt(max(0.0, mse - ref_noise[0])) / level,
                rel_rmse_clamped=math.sqrt(max(0.0, mse_clamped - ref_noise[1])) / level)


def reference_noise(ref_a, ref_b):
    """The variance of the average of two independent renders, (linear, clamped as in
    rel_errors): Var(average) = Var(one) / 2, and Var(one) = mean((a - b)^2) / 2."""
    top = CLAMP * float((0.5 * (ref_a + ref_b)).mean())
    return (float(np.mean((ref_a - ref_b) ** 2)) / 4.0,
            float(np.mean((np.minimum(ref_a, top) - np.minimum(ref_b, top)) ** 2)) / 4.0)


# ------------------------------------------------------------------------------ coray

CORAY_LINE = re.compile(r": ([0-9.]+) s, (\d+) rays")
CORAY_ADAPTIVE = re.compile(r"adaptive AA: ([0-9.]+) shaded rays per pixel")


def coray_render(cfg, scene, out, spp, aa, repeat):
    best, spent = None, 0.0
    for _ in range(repeat):
        if spent > SHORT_RUN:
            break
        stdout, _ = run(cfg.coray + [scene, "-o", out, "--spp", str(spp), "--aa", aa, "--threads", str(cfg.threads),
                         "--width", str(cfg.width), "--height", str(cfg.height)])
        m = CORAY_LINE.search(stdout)
        if not m:
            raise Failed("coray render printed no time: " + stdout)
        seconds, rays = float(m.group(1)), int(m.group(2))
        best = seconds if best is None else min(best, seconds)
        spent += seconds
    a = CORAY_ADAPTIVE.search(stdout)
    samples = float(a.group(1)) if a else float(spp)
    return best, rays, samples


def run_coray(cfg, name, scene, work):
    """coray's references are Monte Carlo estimates too (stratified pixel samples, light
    samples): two of them with render seeds 1 and 2, averaged, their variance taken off
    the ladder's errors as for Cycles; the ladder renders with seed 3, so that its
    samples are not the references' own."""
    paths = []
    for seed in (1, 2):
        seeded = os.path.join(work, "coray_seed%d.json" % seed)
        seeded_scene(scene, seeded, seed)
        ref_path = os.path.join(work, "coray_ref%d.exr" % seed)
        seconds, rays, _ = coray_render(cfg, seeded, ref_path, cfg.coray_ref_spp, "uniform", 1)
        print("  coray reference %d spp, seed %d: %.2f s" % (cfg.coray_ref_spp, seed, seconds), flush=True)
        paths.append(ref_path)
    ref_a, ref_b = cfg.images.load(paths[0]), cfg.images.load(paths[1])
    ref = 0.5 * (ref_a + ref_b)
    ref_noise = reference_noise(ref_a, ref_b)
    print("  coray reference noise (of the average): %.5f of the mean, clamped %.5f"
          % (math.sqrt(ref_noise[0]) / float(ref.mean()), math.sqrt(ref_noise[1]) / float(ref.mean())), flush=True)
    ladder_scene = os.path.join(work, "coray_seed3.json")
    seeded_scene(scene, ladder_scene, 3)
    rows = []
    ladder = [("uniform %d" % n, n, "uniform") for n in (1, 4, 9, 16, 25, 64, 100) if n < cfg.coray_ref_spp]
    ladder += [("adaptive", 1, "adaptive"), ("adaptive_high", 1, "adaptive_high")]
    for setting, spp, aa in ladder:
        out = os.path.join(work, "coray_%s.exr" % setting.replace(" ", "_"))
        seconds, rays, samples = coray_render(cfg, ladder_scene, out, spp, aa, cfg.repeat)
        err = rel_errors(cfg.images.load(out, keep=False), ref, ref_noise)
        rows.append(dict(scene=name, renderer="coray", setting=setting, seconds=seconds, rays_or_samples=samples,
                         rays=rays, **err))
        print("  coray %-14s %8.3f s  rel. RMSE %.5f (corrected %.5f), clamped %.5f  (%.2f samples/px)"
              % (setting, seconds, err["rel_rmse"], err["rel_rmse_corrected"], err["rel_rmse_clamped"], samples),
              flush=True)
    return ref, rows


# ---------------------------------------------------------------------------- POV-Ray

POV_TRACE = re.compile(r"Trace Time:.*\(\s*([0-9.]+) seconds\)")
POV_SAMPLES = re.compile(r"Smpls/Pxl:\s*([0-9.]+)")
POV_RAYS = re.compile(r"^Rays:\s*(\d+)", re.M)


def pov_render(cfg, work, out, aa_args, repeat):
    best, spent = None, 0.0
    for _ in range(repeat):
        if spent > SHORT_RUN:
            break
        cmd = ["povray", "+Iscene.pov", "+O" + out, "+FE", "+W%d" % cfg.width, "+H%d" % cfg.height,
               "+WT%d" % cfg.threads, "-D", "-P"] + aa_args
        stdout, stderr = run(cmd, cwd=work)
        text = stdout + stderr
        m = POV_TRACE.search(text)
        if not m:
            raise Failed("povray printed no trace time:\n" + text[-1500:])
        best = float(m.group(1)) if best is None else min(best, float(m.group(1)))
        spent += float(m.group(1))
    s = POV_SAMPLES.search(text)
    r = POV_RAYS.search(text)
    samples = float(s.group(1)) if s else 0.0
    return best, samples if samples > 0 else 1.0, int(r.group(1)) if r else 0  # no AA reports 0


def pov_reference(cfg, work):
    """POV-Ray's reference render of work/scene.pov into work/pov_ref.exr: (seconds, samples)."""
    seconds, samples, _ = pov_render(cfg, work, "pov_ref.exr", ["+AM2", "+A0.0", "+R%d" % cfg.pov_ref_depth, "+J"], 1)
    return seconds, samples


def run_povray(cfg, name, flat, work, exposure):
    to_povray.write_pov(flat, os.path.join(work, "scene.pov"), exposure, cfg.width, cfg.height)
    seconds, samples = pov_reference(cfg, work)
    print("  POV-Ray reference +AM2 +A0.0 +R%d: %.2f s, %.1f samples/px" % (cfg.pov_ref_depth, seconds, samples),
          flush=True)
    ref = cfg.images.load(os.path.join(work, "pov_ref.exr"))
    rows = []
    for setting, args in cfg.pov_ladder:
        out = "pov_%s.exr" % re.sub(r"[^A-Za-z0-9.]+", "_", setting)
        seconds, samples, rays = pov_render(cfg, work, out, args, cfg.repeat)
        err = rel_errors(cfg.images.load(os.path.join(work, out), keep=False), ref)
        rows.append(dict(scene=name, renderer="povray", setting=setting, seconds=seconds, rays_or_samples=samples,
                         rays=rays, **err))
        print("  POV-Ray %-16s %8.3f s  rel. RMSE %.5f, clamped %.5f  (%.2f samples/px)"
              % (setting, seconds, err["rel_rmse"], err["rel_rmse_clamped"], samples), flush=True)
    return ref / exposure, rows


# ----------------------------------------------------------------------------- Cycles

CYCLES_STATUS = re.compile(r"\| Time:([0-9:.]+) .*\| (Sample 0/(\d+)|Finished)\s*$")


def cycles_sampling_times(log):
    """Per render, in order: (samples, seconds from Cycles' "Sample 0/N" status, after
    scene sync and BVH build, to its "Finished")."""
    def seconds(stamp):
        value = 0.0
        for part in stamp.split(":"):
            value = value * 60.0 + float(part)
        return value

    renders, start = [], None
    for line in log.splitlines():
        m = CYCLES_STATUS.search(line)
        if not m:
            continue
        if m.group(3):
            if start is None:
                start = (int(m.group(3)), seconds(m.group(1)))
        elif start is not None:
            renders.append((start[0], seconds(m.group(1)) - start[1]))
            start = None
    return renders


def cycles_jobs(cfg, flat_path, work, exposure, jobs):
    """Renders `jobs` (to_blender.py's job list) in one Blender run; returns its results
    and its standard output (the status lines)."""
    spec = {"width": cfg.width, "height": cfg.height, "threads": cfg.threads, "exposure": exposure, "jobs": jobs}
    spec_path, results_path = os.path.join(work, "cycles_jobs.json"), os.path.join(work, "cycles_results.json")
    with open(spec_path, "w") as f:
        json.dump(spec, f)
    stdout, stderr = run(["blender", "-b", "--factory-startup", "-noaudio", "-P", os.path.join(HERE, "to_blender.py"),
                          "--", flat_path, spec_path, results_path])
    with open(os.path.join(work, "cycles.log"), "w") as f:
        f.write(stdout + stderr)
    with open(results_path) as f:
        return json.load(f), stdout


def run_cycles(cfg, name, flat_path, work, exposure):
    jobs = [{"samples": cfg.cycles_ref_samples, "seed": seed, "out": os.path.join(work, "cycles_ref%d.exr" % seed),
             "repeat": 1} for seed in (1, 2)]
    for n in cfg.cycles_ladder:
        jobs.append({"samples": n, "seed": 3, "out": os.path.join(work, "cycles_%d.exr" % n),
                     "repeat": cfg.repeat if n <= 8 else 1})
    results, stdout = cycles_jobs(cfg, flat_path, work, exposure, jobs)
    renders = cycles_sampling_times(stdout)
    done = results["jobs"]
    expected = [job["samples"] for job in done for _ in job["call_seconds"]]
    if [n for n, _ in renders] != expected:
        raise Failed("Cycles' status lines do not match the jobs (%s, expected %s samples)"
                     % ([n for n, _ in renders], expected))
    for job in done:
        mine, renders = renders[:len(job["call_seconds"])], renders[len(job["call_seconds"]):]
        job["seconds"] = min(t for _, t in mine)
        job["setup_seconds"] = min(job["call_seconds"]) - job["seconds"]
    print("  Cycles %s: references %d samples: %.1f s, %.1f s (+ %.2f s scene sync and BVH each)"
          % (results["blender"], cfg.cycles_ref_samples, done[0]["seconds"], done[1]["seconds"],
             done[0]["setup_seconds"]), flush=True)
    ref_a, ref_b = cfg.images.load(done[0]["out"]), cfg.images.load(done[1]["out"])
    ref = 0.5 * (ref_a + ref_b)
    ref_noise = reference_noise(ref_a, ref_b)
    print("  Cycles reference noise (of the average): %.5f of the mean, clamped %.5f"
          % (math.sqrt(ref_noise[0]) / float(ref.mean()), math.sqrt(ref_noise[1]) / float(ref.mean())), flush=True)
    rows = []
    for job in done[2:]:
        err = rel_errors(cfg.images.load(job["out"], keep=False), ref, ref_noise)
        rows.append(dict(scene=name, renderer="cycles", setting="%d samples" % job["samples"], seconds=job["seconds"],
                         rays_or_samples=float(job["samples"]), rays=0, **err))
        print("  Cycles %-12s %8.3f s  rel. RMSE %.5f (corrected %.5f), clamped %.5f"
              % ("%d spp" % job["samples"], job["seconds"], err["rel_rmse"], err["rel_rmse_corrected"],
                 err["rel_rmse_clamped"]), flush=True)
    return ref / exposure, rows


# ------------------------------------------------------------------ matte references

def scene_variant(scene, out, edit):
    """Writes `scene` to `out` after edit(data) (which returns False to write nothing),
    its relative file names made absolute so that it loads from anywhere; returns what
    edit returned."""
    with open(scene) as f:
        data = json.load(f)
    base = os.path.dirname(os.path.abspath(scene))

    def absolute(node):
        if isinstance(node, dict):
            return {k: absolute(v) for k, v in node.items()}
        if isinstance(node, list):
            return [absolute(v) for v in node]
        if isinstance(node, str) and not os.path.isabs(node) and os.path.exists(os.path.join(base, node)):
            return os.path.join(base, node)
        return node

    data = absolute(data)
    if not edit(data):
        return False
    with open(out, "w") as f:
        json.dump(data, f)
    return True


def matte_scene(scene, out):
    """Writes `scene` to `out` with every Phong material's specular lobe removed; False
    when the scene has no specular lobe to remove. coray's normalized Phong lobe has no
    exact counterpart in either peer (Cycles' GGX, POV-Ray's highlight without the
    cosine), so their references' means differ from coray's by the lobe's conversion as
    well as by the light transport; the matte scene compares the light transport alone."""
    def remove_lobes(data):
        glossy = False
        for m in data.get("materials", []):
            if m.get("type", "phong") != "phong":
                continue
            glossy = glossy or m.get("specular", 0) not in (0, [0, 0, 0])
            m.pop("specular", None)
            m.pop("exponent", None)
        return glossy
    return scene_variant(scene, out, remove_lobes)


def seeded_scene(scene, out, seed):
    """`scene` with its render seed set to `seed` (coray's samples are deterministic per
    seed: independent references need different seeds)."""
    def set_seed(data):
        data.setdefault("render", {})["seed"] = seed
        return True
    return scene_variant(scene, out, set_seed)


def matte_means(cfg, name, scene, renderers, work):
    """Each peer's reference mean over coray's on the scene's matte variant (see
    matte_scene): {renderer: ratio}, empty when the scene has no specular lobe."""
    work = os.path.join(work, "matte")
    os.makedirs(work, exist_ok=True)
    path = os.path.join(work, "scene.json")
    if not matte_scene(scene, path):
        return {}
    flat_path = os.path.join(work, "flat.json")
    run([os.path.join(cfg.tools, "scene_flatten"), path, flat_path])
    with open(flat_path) as f:
        flat = json.load(f)
    coray_render(cfg, path, os.path.join(work, "coray_ref.exr"), cfg.coray_ref_spp, "uniform", 1)
    coray_mean = float(cfg.images.load(os.path.join(work, "coray_ref.exr")).mean())
    exposure = EXPOSURE_MEAN / coray_mean
    ratios = {}
    if "povray" in renderers:
        to_povray.write_pov(flat, os.path.join(work, "scene.pov"), exposure, cfg.width, cfg.height)
        pov_reference(cfg, work)
        ratios["povray"] = float(cfg.images.load(os.path.join(work, "pov_ref.exr")).mean()) / exposure / coray_mean
    if "cycles" in renderers:
        job = {"samples": cfg.cycles_ref_samples, "seed": 1, "out": os.path.join(work, "cycles_ref.exr"), "repeat": 1}
        cycles_jobs(cfg, flat_path, work, exposure, [job])
        ratios["cycles"] = float(cfg.images.load(job["out"]).mean()) / exposure / coray_mean
    for renderer, ratio in ratios.items():
        print("  %s reference mean / coray's, matte (Phong's specular lobe removed): %.4f" % (renderer, ratio),
              flush=True)
    return ratios


def means_table(means, scenes, renderers):
    """The references' means over coray's, as rendered and matte."""
    peers = [r for r in renderers if r != "coray"]
    lines = ["Reference mean / coray's reference mean (matte: every Phong material's specular lobe removed)",
             "%-10s" % "scene" + "".join("%18s%18s" % (p, p + " matte") for p in peers)]
    for scene in scenes:
        row = "%-10s" % scene
        for p in peers:
            full, matte = means.get((scene, p)), means.get((scene, p + " matte"))
            row += "%18s%18s" % ("%.4f" % full if full else "-", "%.4f" % matte if matte else "-")
        lines.append(row)
    return "\n".join(lines)


# ----------------------------------------------------------------------------- report

def time_to_reach(rows, target, extrapolate=False, metric="rel_rmse_corrected"):
    """(seconds, mark) at which the renderer's best curve (the lower envelope of error
    against time) reaches `target`, interpolated log-log between the two settings
    around it. mark: "" interpolated; "<=" the cheapest setting is already better (its
    time is an upper bound); "~" extrapolated along the slope of the last two points
    (only with extrapolate, for Monte Carlo noise, whose error falls as a power of the
    time); (None, "") out of range."""
    points = sorted((r["seconds"], r[metric]) for r in rows)
    front, best = [], float("inf")
    for t, e in points:
        if 0 < e < best:
            front.append((t, e))
            best = e
    if not front:
        return None, ""
    if front[0][1] <= target:
        return front[0][0], "<="
    for (t0, e0), (t1, e1) in zip(front, front[1:]):
        if e0 >= target >= e1:
            f = math.log(e0 / target) / math.log(e0 / e1)
            return math.exp(math.log(t0) + f * math.log(t1 / t0)), ""
    if extrapolate and len(front) >= 2:
        (t0, e0), (t1, e1) = front[-2], front[-1]
        slope = math.log(e1 / e0) / math.log(t1 / t0)
        if slope < 0:
            return t1 * (target / e1) ** (1.0 / slope), "~"
    return None, ""


def report(rows, scenes, renderers, metric="rel_rmse_corrected"):
    lines = [metric + ": time to reach a relative error (s of render time, interpolated on each renderer's best curve; "
             "'<=': its cheapest setting is already better; '~': Cycles extrapolated along the slope of its "
             "last two points; '-': not reached; ratios < 1: coray is faster)"]
    head = "%-6s %7s" % ("scene", "error") + "".join(" %12s" % r for r in renderers)
    head += "".join(" %15s" % ("coray/" + r) for r in renderers if r != "coray")
    lines.append(head)
    for scene in scenes:
        for target in TARGETS:
            cells, times = [], {}
            for r in renderers:
                mine = [x for x in rows if x["scene"] == scene and x["renderer"] == r]
                t, mark = time_to_reach(mine, target, extrapolate=(r == "cycles"), metric=metric)
                times[r] = (t, mark)
                cells.append(" %12s" % ("-" if t is None else "%s%.3g" % (mark, t)))
            for r in renderers:
                if r == "coray":
                    continue
                (tc, mc), (tp, mp) = times["coray"], times[r]
                # An upper bound on either side bounds the ratio one way; on both, not at all.
                bound = {("<=", "<="): None, ("<=", ""): "<=", ("<=", "~"): "<=", ("", "<="): ">=",
                         ("~", "<="): ">="}.get((mc, mp), "")
                ok = tc and tp and bound is not None
                cells.append(" %15s" % ("%s%.3g" % (bound, tc / tp) if ok else "-"))
            lines.append("%-6s %7g" % (scene, target) + "".join(cells))
    return "\n".join(lines)


def tonemap(image, key=0.18):
    """The same global Reinhard + sRGB for every renderer's reference (display only)."""
    lum = 0.2126 * image[..., 0] + 0.7152 * image[..., 1] + 0.0722 * image[..., 2]
    scale = key / math.exp(float(np.mean(np.log(1e-4 + np.maximum(lum, 0)))))
    x = image * scale
    x = x / (1.0 + x)
    x = np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(np.maximum(x, 0), 1 / 2.4) - 0.055)
    return np.clip(x, 0, 1)


# ------------------------------------------------------------------------------- main

# name: (scene file or None for the generated edge scene, full size, quick size,
# POV-Ray's reference depth full/quick). The room has nine lights, one of them an area
# light of 16 shadow rays per shading point, and costs every renderer several times
# the demo per pixel: it is measured at a quarter of the pixels.
SCENES = {
    "edges": (None, (512, 384), (192, 144), (5, 3)),
    "demo": ("scenes/demo.json", (512, 384), (192, 144), (4, 3)),
    "room": ("scenes/room.json", (256, 192), (128, 96), (4, 3)),
    # The classic Cornell box with its ceiling panel as a rectangle light (issue 15's
    # time-to-error scene): 1024x768 as the issue asks.
    "cornell": ("scenes/cornell.json", (1024, 768), (256, 192), (4, 3)),
}


def configure(args):
    cfg = argparse.Namespace()
    cfg.quick = args.quick
    cfg.build = os.path.abspath(args.build)
    cfg.tools = os.path.abspath(args.tools or os.path.join(cfg.build, "bench"))
    cfg.coray = [os.path.join(cfg.build, "coray"), "render"]
    cfg.threads = args.threads or os.cpu_count()
    cfg.images = Images(cfg.tools)
    if args.quick:
        cfg.repeat, cfg.coray_ref_spp, cfg.cycles_ref_samples = 1, 64, 64
        cfg.pov_ladder = [("no AA", ["-A"]), ("+A0.3 +R2", ["+AM2", "+A0.3", "+R2", "+J"]),
                          ("+A0.1 +R3", ["+AM2", "+A0.1", "+R3", "+J"])]
        cfg.cycles_ladder = [1, 4, 16]
    else:
        cfg.repeat, cfg.coray_ref_spp, cfg.cycles_ref_samples = 3, 256, 256
        cfg.pov_ladder = [("no AA", ["-A"])]
        for depth in (2, 3):
            for threshold in ("0.3", "0.1", "0.03"):
                cfg.pov_ladder.append(("+A%s +R%d" % (threshold, depth),
                                       ["+AM2", "+A" + threshold, "+R%d" % depth, "+J"]))
        cfg.cycles_ladder = [1, 2, 4, 8, 16, 32, 64, 128]
    return cfg


def scene_size(cfg, name):
    _, full, quick, depth = SCENES[name]
    cfg.width, cfg.height = quick if cfg.quick else full
    cfg.pov_ref_depth = depth[1] if cfg.quick else depth[0]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--build", default=os.path.join(REPO, "build", "release"),
                        help="the build folder of the coray program (default build/release)")
    parser.add_argument("--tools", help="where scene_flatten and image_to_npy are (default BUILD/bench)")
    parser.add_argument("--threads", type=int, default=0, help="default: every core")
    parser.add_argument("--scenes", default=",".join(SCENES))
    parser.add_argument("--renderers", default="coray,povray,cycles")
    parser.add_argument("--table-only", action="store_true",
                        help="print the table and redraw the plot from DIR/peer_error.csv, render nothing")
    args, unknown = parser.parse_known_args()
    if unknown:
        print("peer_bench: ignoring %s" % " ".join(unknown))
    if args.table_only:
        return table_only(os.path.abspath(args.out))
    cfg = configure(args)
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    for path in (cfg.coray[0], os.path.join(cfg.tools, "scene_flatten"), os.path.join(cfg.tools, "image_to_npy")):
        if not os.access(path, os.X_OK):
            target = os.path.basename(path).replace("coray", "coray_cli")
            print("peer_bench: %s not found (build it: cmake --build %s --target %s)" % (path, cfg.build, target),
                  file=sys.stderr)
            return 1
    renderers = ["coray"]
    for name, program in (("povray", "povray"), ("cycles", "blender")):
        if name not in args.renderers.split(","):
            continue
        if shutil.which(program):
            renderers.append(name)
        else:
            print("peer_bench: %s not installed: skipping %s (tools/bootstrap.sh installs it for make bench)"
                  % (program, name))
    versions = {}
    if "povray" in renderers:
        stdout, stderr = run(["povray", "--version"])
        versions["povray"] = next((l for l in (stdout + stderr).splitlines() if l.startswith("POV-Ray")), "?")
    if "cycles" in renderers:
        versions["cycles"] = run(["blender", "--version"])[0].splitlines()[0].strip()
    scenes = [s for s in args.scenes.split(",") if s in SCENES]
    rows, refs, failures, sizes, means = [], {}, [], {}, {}
    start = time.time()
    for name in scenes:
        scene_size(cfg, name)
        sizes[name] = "%dx%d" % (cfg.width, cfg.height)
        work = os.path.join(out, "peers", name)
        os.makedirs(work, exist_ok=True)
        scene = SCENES[name][0]
        scene = os.path.join(REPO, scene) if scene else \
            edge_scene.write_edge_scene(os.path.join(work, "edges.json"), cfg.width, cfg.height)
        flat_path = os.path.join(work, "flat.json")
        stdout, _ = run([os.path.join(cfg.tools, "scene_flatten"), scene, flat_path])
        print("=== %s at %dx%d, %d threads: %s" % (name, cfg.width, cfg.height, cfg.threads, stdout.strip()),
              flush=True)
        with open(flat_path) as f:
            flat = json.load(f)
        coray_ref, coray_rows = run_coray(cfg, name, scene, work)
        rows += coray_rows
        refs[(name, "coray")] = coray_ref
        exposure = EXPOSURE_MEAN / float(coray_ref.mean())
        for renderer, function, arg in (("povray", run_povray, flat), ("cycles", run_cycles, flat_path)):
            if renderer not in renderers:
                continue
            try:
                ref, peer_rows = function(cfg, name, arg, work, exposure)
                rows += peer_rows
                refs[(name, renderer)] = ref
                means[(name, renderer)] = float(ref.mean()) / float(coray_ref.mean())
                print("  %s reference mean / coray's: %.4f" % (renderer, means[(name, renderer)]), flush=True)
            except Failed as error:
                failures.append("%s on %s: %s" % (renderer, name, error))
                print("peer_bench: %s failed on %s, skipped:\n%s" % (renderer, name, error), file=sys.stderr)
        if SCENES[name][0] and len(renderers) > 1:
            try:
                for renderer, ratio in matte_means(cfg, name, scene, renderers, work).items():
                    means[(name, renderer + " matte")] = ratio
            except Failed as error:
                failures.append("matte references on %s: %s" % (name, error))
                print("peer_bench: matte references failed on %s:\n%s" % (name, error), file=sys.stderr)
    fields = ["scene", "renderer", "setting", "seconds", "rel_rmse", "rays_or_samples", "rel_rmse_corrected",
              "rel_rmse_clamped", "rays"]
    with open(os.path.join(out, "peer_error.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({k: ("%.6g" % r[k] if isinstance(r[k], float) else r[k]) for k in fields})
    with open(os.path.join(out, "peer_machine.txt"), "w") as f:
        f.write("date: %s\ncpu: %s, %d logical cpus\nthreads: %d\nsizes: %s\nrepeat: up to %d (while under %g s)\n"
                "coray: %s\npeers: %s\nbench seconds: %.0f\n"
                % (time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()), cpu_model(), os.cpu_count(), cfg.threads,
                   json.dumps(sizes), cfg.repeat, SHORT_RUN, cfg.coray[0], json.dumps(versions), time.time() - start))
    plot_peers.plot(os.path.join(out, "peer_error.csv"), os.path.join(out, "peer_error.png"))
    shown = {k: tonemap(v) for k, v in refs.items()}
    for (scene, renderer), image in shown.items():
        plot_peers.save_image(image, os.path.join(out, "peers", scene, "%s_ref.png" % renderer))
    plot_peers.references(shown, scenes, renderers, os.path.join(out, "peer_refs.png"))
    table = report(rows, scenes, renderers) + "\n\n" + report(rows, scenes, renderers, "rel_rmse_clamped")
    if len(renderers) > 1:
        table += "\n\n" + means_table(means, scenes, renderers)
        with open(os.path.join(out, "peer_means.json"), "w") as f:
            json.dump({"renderers": renderers, "means": [[s, r, m] for (s, r), m in means.items()]}, f, indent=1)
    print(table)
    with open(os.path.join(out, "peer_table.txt"), "w") as f:
        f.write(table + "\n")
    print("wrote %s/peer_error.csv, peer_error.png, peer_refs.png, peer_table.txt (%d threads, %.0f s)"
          % (out, cfg.threads, time.time() - start))
    for failure in failures:
        print("peer_bench: FAILED " + failure.splitlines()[0], file=sys.stderr)
    return 0


def table_only(out):
    with open(os.path.join(out, "peer_error.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k in ("seconds", "rel_rmse", "rel_rmse_corrected", "rel_rmse_clamped", "rays_or_samples"):
            r[k] = float(r[k])
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    renderers = list(dict.fromkeys(r["renderer"] for r in rows))
    plot_peers.plot(os.path.join(out, "peer_error.csv"), os.path.join(out, "peer_error.png"))
    print(report(rows, scenes, renderers) + "\n\n" + report(rows, scenes, renderers, "rel_rmse_clamped"))
    means_path = os.path.join(out, "peer_means.json")
    if os.path.exists(means_path):
        with open(means_path) as f:
            saved = json.load(f)
        print("\n" + means_table({(s, r): m for s, r, m in saved["means"]}, scenes, saved["renderers"]))
    return 0


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor()


if __name__ == "__main__":
    sys.exit(main())
