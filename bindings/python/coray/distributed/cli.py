"""coray-dask: the jobs of coray.distributed from a shell.

    coray-dask render SCENE --scheduler tcp://host:8786 -o out.exr --png out.png [--width W --height H --tile T]
    coray-dask render SCENE --local 2 ...                      # a LocalCluster of 2 worker processes
    coray-dask frames SCENE FRAMES.json --output 'out/frame_{index:04d}.png' --scheduler ...
    coray-dask lux SCENE SENSORS.npy -o lux.npy --scheduler ...       # SENSORS: (N, 6) points, normals
    coray-dask daylight SCENE TIMES.json SENSORS.npy -o series.npy --scheduler ...

Also ``python -m coray.distributed``. Errors print the coray message (exit 1).
"""
from __future__ import annotations

import argparse
import contextlib
import json
import sys
from typing import Any, Iterator, Optional, Sequence

import numpy as np

import coray


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="coray-dask", description="coray on a Dask cluster")
    sub = parser.add_subparsers(dest="command", required=True)

    def common(p: argparse.ArgumentParser) -> None:
        p.add_argument("scene", help="scene file (.json, .gltf, .glb, .obj)")
        where = p.add_mutually_exclusive_group()
        where.add_argument("--scheduler", metavar="ADDRESS", help="a running scheduler (tcp://host:8786)")
        where.add_argument("--local", type=int, metavar="N", default=None,
                           help="start a LocalCluster of N worker processes (default when no scheduler: 2)")
        p.add_argument("--threads-per-worker", type=int, default=1, help="with --local (default 1)")
        p.add_argument("--shared-path", action="store_true",
                       help="workers read the scene at its path (shared file system) instead of receiving it")
        p.add_argument("--asset", action="append", default=[], help="another file or folder to ship (repeatable)")
        p.add_argument("--no-progress", action="store_true", help="no progress bar")

    r = sub.add_parser("render", help="one frame in tiles, assembled, EXR and PNG written once")
    common(r)
    r.add_argument("-o", "--output", help="EXR file")
    r.add_argument("--png", help="PNG file (the scene's tone mapping)")
    r.add_argument("--width", type=int)
    r.add_argument("--height", type=int)
    r.add_argument("--spp", type=int)
    r.add_argument("--aa", choices=["uniform", "off", "adaptive", "adaptive_high"])
    r.add_argument("--tile", type=int, help="tile side, a multiple of 64 (default: the cost model's choice)")

    f = sub.add_parser("frames", help="a sequence of frames described in JSON")
    common(f)
    f.add_argument("frames", help="JSON file: a list of frames, or {defaults, frames}")
    f.add_argument("--output", help="file pattern, e.g. 'out/frame_{index:04d}.png' (.exr or .png)")

    lux = sub.add_parser("lux", help="illuminance at sensors")
    common(lux)
    lux.add_argument("sensors", help=".npy or text file of (N, 6) rows: x y z nx ny nz")
    lux.add_argument("-o", "--output", required=True, help=".npy file of N lux values")
    lux.add_argument("--seed", type=int, default=0)

    d = sub.add_parser("daylight", help="illuminance at sensors for a series of daylights")
    common(d)
    d.add_argument("times", help="JSON file: a list of coray.Daylight field objects")
    d.add_argument("sensors", help=".npy or text file of (N, 6) rows: x y z nx ny nz")
    d.add_argument("-o", "--output", required=True, help=".npy file of (T, N) lux values")
    d.add_argument("--seed", type=int, default=0)
    return parser


@contextlib.contextmanager
def _client(args: argparse.Namespace) -> Iterator[Any]:
    from distributed import Client, LocalCluster
    if args.scheduler:
        with Client(args.scheduler) as client:
            yield client
        return
    n = args.local if args.local is not None else 2
    with LocalCluster(n_workers=n, threads_per_worker=args.threads_per_worker, processes=True,
                      dashboard_address=":0") as cluster, Client(cluster) as client:
        print(f"coray-dask: local cluster of {n} workers, dashboard {client.dashboard_link}", file=sys.stderr)
        yield client


def _sensors(path: str) -> tuple[np.ndarray, np.ndarray]:
    rows = np.load(path) if path.endswith(".npy") else np.loadtxt(path, ndmin=2)
    rows = np.asarray(rows, dtype=np.float32)
    if rows.ndim != 2 or rows.shape[1] != 6:
        raise coray.InvalidArgument(f"{path}: sensors have shape {rows.shape}, expected (N, 6): x y z nx ny nz")
    return rows[:, :3], rows[:, 3:]


def run(args: argparse.Namespace) -> int:
    from coray.distributed import ClusterScene, SceneSource
    source = SceneSource.shared_path(args.scene) if args.shared_path else SceneSource.from_file(args.scene, args.asset)
    progress = not args.no_progress
    with _client(args) as client, ClusterScene(client, source) as scene:
        if args.command == "render":
            render: dict[str, Any] = {}
            for key in ("width", "height", "spp", "aa"):
                if getattr(args, key) is not None:
                    render[key] = getattr(args, key)
            if not (args.output or args.png):
                raise coray.InvalidArgument("render: give -o OUT.exr and/or --png OUT.png")
            _fb, report = scene.render_tiled({"render": render} if render else None, tile=args.tile,
                                             exr=args.output, png=args.png, progress=progress)
            print(f"coray-dask: {report.width}x{report.height} in {report.tiles} tiles of {report.tile} on "
                  f"{report.workers} workers, {report.seconds:.2f} s", file=sys.stderr)
        elif args.command == "frames":
            written = scene.render_frames(args.frames, output=args.output, progress=progress)
            missing = [i for i, v in written.items() if not isinstance(v, str)]
            if missing:
                raise coray.InvalidArgument(f"frames {missing[:5]} have no output: give --output PATTERN")
            print(f"coray-dask: {len(written)} frames written", file=sys.stderr)
        elif args.command == "lux":
            points, normals = _sensors(args.sensors)
            np.save(args.output, scene.illuminance(points, normals, seed=args.seed, progress=progress))
        elif args.command == "daylight":
            with open(args.times, encoding="utf-8") as f:
                times = json.load(f)
            points, normals = _sensors(args.sensors)
            np.save(args.output, scene.daylight_series(times, points, normals, seed=args.seed, progress=progress))
    return 0


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = _parser().parse_args(argv)
    try:
        return run(args)
    except (coray.Error, OSError) as error:
        print(f"coray-dask: {error}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
