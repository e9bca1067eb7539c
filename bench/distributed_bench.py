#!/usr/bin/env python3
"""coray.distributed on this machine: the speedup of a tiled frame from 1 to 2 Dask
workers, the per-task overhead, and the cost model's projection for 10 and 100
workers with its inputs.

    python3 bench/distributed_bench.py --out build/bench [--scene scenes/demo.json]
        [--width 960 --height 640 --spp 4] [--runs 3] [--quick]

Writes OUT/distributed.csv (one row per measurement) and OUT/distributed.md (the
same as a report). Each LocalCluster has worker processes of one thread (one device
thread each), so 2 workers use the machine's 2 cores; the one-process render with one
and with two device threads is measured beside them. Needs coray importable (make
bench installs it: make python) and dask[distributed] (tools/bootstrap.sh).
"""
from __future__ import annotations

import argparse
import contextlib
import csv
import os
import statistics
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", required=True)
    parser.add_argument("--scene", default=str(REPO / "scenes" / "demo.json"))
    parser.add_argument("--width", type=int, default=960)
    parser.add_argument("--height", type=int, default=640)
    parser.add_argument("--spp", type=int, default=4)
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--quick", action="store_true", help="a small frame, one run")
    args = parser.parse_args()
    if args.quick:
        args.width, args.height, args.spp, args.runs = 384, 256, 1, 1

    import coray
    import coray.distributed as cd
    from coray.distributed.cost import CostModel
    from distributed import Client, LocalCluster

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    frame = {"render": {"width": args.width, "height": args.height, "spp": args.spp}}
    rows: list[dict] = []

    # One process, for reference (and the image every distributed run must equal).
    with coray.load_scene(args.scene) as loaded:
        want = None
        for threads in (1, 2):
            with coray.load_scene(args.scene, device=coray.Device(threads=threads)) as one:
                times = []
                for _ in range(args.runs):
                    start = time.perf_counter()
                    fb, _ = one.render(width=args.width, height=args.height, samples_per_pixel=args.spp)
                    times.append(time.perf_counter() - start)
                want = np.array(fb.rgba) if want is None else want
                rows.append({"what": "one process", "workers": 0, "threads": threads, "seconds": min(times)})

    tile = 128
    results = {}
    load_before = os.getloadavg()[0]
    with contextlib.ExitStack() as stack:
        clients, scenes = {}, {}
        for workers in (1, 2):
            cluster = stack.enter_context(LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                                       dashboard_address=":0", silence_logs=50))
            clients[workers] = stack.enter_context(Client(cluster))
            clients[workers].wait_for_workers(workers, timeout=120)
            scenes[workers] = stack.enter_context(cd.ClusterScene(clients[workers], args.scene))
            scenes[workers].render_tiled(frame, tile=tile)  # every worker loads the scene once
        # 1 and 2 workers alternate, so that the machine's other load falls on both alike.
        times: dict[int, list[float]] = {1: [], 2: []}
        for _ in range(args.runs):
            for workers in (1, 2):
                fb, report = scenes[workers].render_tiled(frame, tile=tile)
                times[workers].append(report.seconds)
                if np.array(fb.rgba).tobytes() != want.tobytes():
                    print("distributed_bench: the tiled frame differs from the one-process frame", file=sys.stderr)
                    return 1
        for workers in (1, 2):
            client = clients[workers]
            results[workers] = min(times[workers])
            rows.append({"what": f"tiled {tile}x{tile} (best of {args.runs}; median "
                                 f"{statistics.median(times[workers]):.3f} s)", "workers": workers, "threads": 1,
                         "seconds": min(times[workers]), "tiles": report.tiles})
            overhead = [cd.measure_task_overhead(client, 400 if not args.quick else 100) for _ in range(3)]
            rows.append({"what": "task overhead (no-op tasks, per task per worker)", "workers": workers,
                         "threads": 1, "seconds": statistics.median(overhead)})
            latency = []
            for _ in range(20):
                start = time.perf_counter()
                client.submit(cd._worker.noop, 0, pure=False).result()
                latency.append(time.perf_counter() - start)
            rows.append({"what": "one task's round trip", "workers": workers, "threads": 1,
                         "seconds": statistics.median(latency)})
            if workers == 1:
                probe = scenes[1].cost_model(frame, probe_pixels=args.width * args.height // 16,
                                             overhead=statistics.median(overhead))
                # What a tile task cost beyond its pixels in the 1-worker run: the
                # scheduler's round trip per task (one worker holds about one task at a
                # time), the result's transfer, the Python around the render.
                effective = (results[1] - probe.seconds_per_pixel * args.width * args.height) / report.tiles
                rows.append({"what": "tile task overhead in the tiled render (1 worker)", "workers": 1,
                             "threads": 1, "seconds": effective})
                # Client side: copying tiles in, measured on the frame just assembled.
                start = time.perf_counter()
                for x in range(0, args.width, tile):
                    for y in range(0, args.height, tile):
                        fb.rgba[y:y + tile, x:x + tile] = want[y:y + tile, x:x + tile]
                copy_seconds = time.perf_counter() - start
                # The projection takes the larger of the two overheads measured.
                model = CostModel(probe.seconds_per_pixel, max(probe.task_overhead, effective),
                                  client_bytes_per_second=16 * args.width * args.height / copy_seconds)
        # The same frame in the tiles the cost model chooses for each worker count.
        chosen = {w: model.choose_tile(args.width, args.height, w) for w in (1, 2)}
        model_times: dict[int, list[float]] = {1: [], 2: []}
        for _ in range(args.runs):
            for workers in (1, 2):
                fb, report = scenes[workers].render_tiled(frame, tile=chosen[workers])
                model_times[workers].append(report.seconds)
                if np.array(fb.rgba).tobytes() != want.tobytes():
                    print("distributed_bench: the tiled frame differs from the one-process frame", file=sys.stderr)
                    return 1
        for workers in (1, 2):
            rows.append({"what": f"tiled {chosen[workers]}x{chosen[workers]}, the cost model's tile (best of "
                                 f"{args.runs}; median {statistics.median(model_times[workers]):.3f} s)",
                         "workers": workers, "threads": 1, "seconds": min(model_times[workers]),
                         "tiles": model.tiles(args.width, args.height, chosen[workers])})
        model_speedup = min(model_times[1]) / min(model_times[2])
    load_after = os.getloadavg()[0]

    speedup = results[1] / results[2]
    rows.append({"what": f"speedup 1 -> 2 workers, {tile}x{tile} tiles", "workers": 2, "threads": 1,
                 "seconds": results[2], "speedup": speedup})
    rows.append({"what": "speedup 1 -> 2 workers, the cost model's tiles", "workers": 2, "threads": 1,
                 "seconds": min(model_times[2]), "speedup": model_speedup})
    projections = []
    for width, height in ((args.width, args.height), (3840, 2160), (16384, 16384)):
        for workers in (1, 2, 10, 100):
            p = model.projection(width, height, workers)
            projections.append(p)
            rows.append({"what": f"projection {width}x{height}", "workers": workers, "threads": 1,
                         "seconds": p["seconds"], "tiles": p["tiles"], "tile": p["tile"], "speedup": p["speedup"]})

    fields = ["what", "workers", "threads", "seconds", "tiles", "tile", "speedup"]
    with open(out / "distributed.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in fields})

    lines = [f"# coray.distributed on this machine ({os.cpu_count()} cores)", "",
             f"Scene {Path(args.scene).name}, {args.width}x{args.height}, spp {args.spp}, tiles {tile}x{tile}, "
             f"best of {args.runs}; workers are processes of one thread. Load average "
             f"{load_before:.2f} before, {load_after:.2f} after (other work on the machine).", "",
             "| what | workers | threads | seconds | note |", "| --- | --- | --- | --- | --- |"]
    for r in rows:
        if r["what"].startswith("projection"):
            continue
        note = f"speedup {r['speedup']:.2f}" if "speedup" in r else (f"{r['tiles']} tiles" if "tiles" in r else "")
        lines.append(f"| {r['what']} | {r['workers'] or '-'} | {r['threads']} | {r['seconds']:.4f} | {note} |")
    lines += ["", "Cost model inputs: seconds_per_pixel = %.3g (64 x 64 windows on one worker), task_overhead = %.3g s "
              "(the larger of the no-op and the tile task overhead), "
              "client_bytes_per_second = %.3g." % (model.seconds_per_pixel, model.task_overhead,
                                                   model.client_bytes_per_second), "",
              "| frame | workers | tile | tiles | projected seconds | speedup |", "| --- | --- | --- | --- | --- | --- |"]
    for p in projections:
        lines.append(f"| {p['width']}x{p['height']} | {p['workers']} | {p['tile']} | {p['tiles']} | "
                     f"{p['seconds']:.3f} | {p['speedup']:.1f} |")
    (out / "distributed.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
