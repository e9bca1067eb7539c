#!/usr/bin/env python3
"""Overhead of the Python binding over direct C calls through cffi.

(a) per call: ``Scene.intersect(ray)`` against ``lib.coray_intersect1`` called
    directly with preallocated CorayRay/CorayHit cdata, both from a Python loop;
(b) per batch: ``Scene.intersect_rays(rays)`` against ``lib.coray_intersect_stream``
    called directly on pointers made once from the same NumPy buffers (no checks, no
    allocation), for batch sizes from 1 ray up to --rays (default 10^6).

Prints the ratios and writes bench_overhead.csv to --out. Timings are the minimum
over --repeat runs (wall clock, time.perf_counter).

    python3 bindings/python/bench_overhead.py --out build/bench
"""
from __future__ import annotations

import argparse
import csv
import math
import platform
import time
from pathlib import Path
from typing import Callable

import os
import sys

import numpy as np

# Run as a script, this folder comes first on sys.path and its coray/ source tree
# would shadow the installed package unless the extension was built in place.
_HERE = Path(__file__).resolve().parent
if not any((_HERE / "coray").glob("_coray_cffi*")):
    sys.path[:] = [p for p in sys.path if Path(p or os.getcwd()).resolve() != _HERE]

import coray  # noqa: E402
from coray._ffi import ffi, lib  # noqa: E402


def best_of(repeat: int, function: Callable[[], object]) -> float:
    best = math.inf
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best


def grid_mesh(n: int) -> tuple[np.ndarray, np.ndarray]:
    """A bumpy n x n height field over [-1, 1]^2: 2 n^2 triangles."""
    xs = np.linspace(-1, 1, n + 1, dtype=np.float32)
    x, y = np.meshgrid(xs, xs, indexing="xy")
    z = 0.1 * np.sin(6 * x) * np.cos(5 * y)
    vertices = np.stack([x, y, z], axis=-1).reshape(-1, 3).astype(np.float32)
    i, j = np.meshgrid(np.arange(n), np.arange(n), indexing="xy")
    a = (j * (n + 1) + i).reshape(-1)
    b, c, d = a + 1, a + n + 2, a + n + 1
    indices = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)]).astype(np.uint32)
    return vertices, indices


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", type=Path, default=Path("build/bench"), help="folder of the CSV")
    parser.add_argument("--rays", type=int, default=10**6, help="largest batch (default 10^6)")
    parser.add_argument("--calls", type=int, default=100_000, help="single-ray calls in (a)")
    parser.add_argument("--repeat", type=int, default=5, help="runs per timing; the minimum is kept")
    parser.add_argument("--config", default="", help="device config string")
    parser.add_argument("--grid", type=int, default=128, help="height field resolution (2 n^2 triangles)")
    args = parser.parse_args()

    rng = np.random.default_rng(7)
    rows: list[dict[str, object]] = []
    with coray.Device(args.config or None) as device:
        vertices, indices = grid_mesh(args.grid)
        geometry = coray.Geometry(device)
        geometry.set_vertices(vertices)
        geometry.set_indices(indices)
        geometry.commit()
        scene = coray.Scene(device)
        scene.attach(coray.Instance(device, geometry))
        scene.commit()
        origins = np.column_stack([rng.uniform(-1.2, 1.2, (args.rays, 2)), np.full(args.rays, 2.0)])
        targets = np.column_stack([rng.uniform(-1, 1, (args.rays, 2)), np.zeros(args.rays)])
        rays = coray.make_rays(origins, targets - origins)
        print(f"coray {coray.version()}, device isa={device.isa} threads={device.threads}, "
              f"{len(indices)} triangles, Python {platform.python_version()}")

        # (a) per call
        calls = min(args.calls, args.rays)
        ray_objects = [coray.Ray(tuple(map(float, origins[k])), tuple(map(float, targets[k] - origins[k])))
                       for k in range(calls)]
        c_rays = ffi.new("CorayRay[]", calls)
        ffi.memmove(c_rays, rays[:calls].tobytes(), calls * coray.RAY_DTYPE.itemsize)
        c_hit = ffi.new("CorayHit *")
        handle = scene.handle
        intersect1 = lib.coray_intersect1

        def python_single() -> None:
            for ray in ray_objects:
                scene.intersect(ray)

        def direct_single() -> None:
            for k in range(calls):
                intersect1(handle, c_rays + k, c_hit)

        t_python = best_of(args.repeat, python_single)
        t_direct = best_of(args.repeat, direct_single)
        overhead_us = (t_python - t_direct) / calls * 1e6
        print(f"(a) intersect(ray): {t_python / calls * 1e6:8.3f} us/call; direct lib.coray_intersect1:"
              f" {t_direct / calls * 1e6:8.3f} us/call; ratio {t_python / t_direct:6.2f}; "
              f"overhead {overhead_us:.3f} us/call")
        rows.append({"test": "intersect1_per_call", "batch": 1, "calls": calls,
                     "python_s": t_python, "direct_s": t_direct, "ratio": t_python / t_direct,
                     "overhead_us_per_call": overhead_us})

        # (b) per batch
        sizes = sorted({s for s in (1, 64, 4096, 65536, args.rays) if s <= args.rays})
        for size in sizes:
            batch = rays[:size]
            out = np.empty(size, coray.HIT_DTYPE)
            ray_pointer = ffi.from_buffer("CorayRay[]", batch)
            hit_pointer = ffi.from_buffer("CorayHit[]", out, require_writable=True)
            loops = max(1, min(10_000, 200_000 // size))
            stream = lib.coray_intersect_stream

            def python_batch() -> None:
                for _ in range(loops):
                    scene.intersect_rays(batch, out=out)

            def python_batch_alloc() -> None:
                for _ in range(loops):
                    scene.intersect_rays(batch)

            def direct_batch() -> None:
                for _ in range(loops):
                    stream(handle, ray_pointer, hit_pointer, size)

            t_direct = best_of(args.repeat, direct_batch) / loops
            t_python = best_of(args.repeat, python_batch) / loops
            t_alloc = best_of(args.repeat, python_batch_alloc) / loops
            expected = np.empty(size, coray.HIT_DTYPE)
            stream(handle, ray_pointer, ffi.from_buffer("CorayHit[]", expected, require_writable=True), size)
            assert expected.tobytes() == scene.intersect_rays(batch).tobytes()
            print(f"(b) batch {size:8d}: intersect_rays {t_python * 1e6:10.2f} us (with new result "
                  f"{t_alloc * 1e6:10.2f} us); direct stream {t_direct * 1e6:10.2f} us "
                  f"({size / t_direct / 1e6:7.2f} Mrays/s); ratio {t_python / t_direct:6.3f}; "
                  f"overhead {(t_python - t_direct) * 1e6:7.2f} us/batch")
            rows.append({"test": "intersect_stream_per_batch", "batch": size, "calls": loops,
                         "python_s": t_python, "direct_s": t_direct, "ratio": t_python / t_direct,
                         "overhead_us_per_call": (t_python - t_direct) * 1e6,
                         "python_new_result_s": t_alloc, "direct_mrays_per_s": size / t_direct / 1e6})

    args.out.mkdir(parents=True, exist_ok=True)
    path = args.out / "bench_overhead.csv"
    fields = ["test", "batch", "calls", "python_s", "direct_s", "ratio", "overhead_us_per_call",
              "python_new_result_s", "direct_mrays_per_s"]
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
