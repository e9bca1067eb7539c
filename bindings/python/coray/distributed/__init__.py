"""coray.distributed: frames, tiles of one large frame, and illuminance grids and
daylight series rendered on a Dask cluster (``dask.distributed``), each result
bit-identical to the same work done by :func:`coray.render` (or
:meth:`coray.Scene.illuminance`) in one process.

Example (a laptop: a local cluster of two worker processes)::

    from dask.distributed import Client, LocalCluster
    import coray.distributed as cd

    with LocalCluster(n_workers=2, threads_per_worker=1) as cluster, Client(cluster) as client:
        with cd.ClusterScene(client, "scenes/demo.json") as scene:
            fb, report = scene.render_tiled(width=1920, height=1080, exr="demo.exr", png="demo.png")
            for index, rgba in scene.iter_frames({"frames": [{"camera": {"position": [0, 2, 6]}}]}):
                ...
            lux = scene.illuminance(points, normals)            # (N,) float32

What travels (docs/distributed.md): the scene's files once per worker (a worker
plugin, so restarted and new workers get them too); per task only the scene's
digest, the frame description (a small dict) and the window or sensor chunk; back
each task's pixels (16 bytes a pixel) or lux (4 bytes a sensor).
"""
from __future__ import annotations

import dataclasses
import json
import math
import os
import time
import uuid
from dataclasses import dataclass
from typing import Any, Callable, Iterable, Iterator, Mapping, Optional, Sequence, Union

import numpy as np

import coray
from coray.errors import invalid_argument

from coray.distributed import _worker
from coray.distributed._source import SceneSource
from coray.distributed.cost import GRID, CostModel

__all__ = ["ClusterScene", "CostModel", "SceneSource", "TiledReport", "load_frames", "measure_task_overhead",
           "render_frames", "render_tiled", "illuminance", "daylight_series"]

Progress = Union[None, bool, Callable[[int, int], Any]]


def _distributed() -> Any:
    try:
        import distributed
    except ImportError as error:  # pragma: no cover - bootstrap installs it
        raise ImportError("coray.distributed needs Dask's distributed package "
                          "(pip install 'dask[distributed]')") from error
    return distributed


def load_frames(frames: Any) -> list[dict[str, Any]]:
    """Frame descriptions from a JSON file path, a JSON string, a list of dicts, or a
    dict ``{"defaults": {...}, "frames": [...]}`` (defaults merged under each frame,
    one level deep). Each frame may have ``camera`` (camera fields: ``position``,
    ``look_at``, ``up``, ``fov`` or ``vertical_fov_degrees``, ``type``,
    ``aperture_radius``, ``focus_distance``), ``render`` (render settings: ``spp`` or
    ``samples_per_pixel``, ``aa`` or ``aa_mode``, ``width``, ``height``, ``seed``,
    ...), ``instances`` (instance index, instance name or once-placed mesh name ->
    scene-format keys, e.g. ``{"transform": {...}}``), ``lights`` (light index ->
    scene-format keys), ``daylight`` (:class:`coray.Daylight` fields, plus ``sun`` and
    ``sky``: true by default) and ``output`` (a file name pattern with ``{index}``)."""
    if isinstance(frames, (str, os.PathLike)):
        text = os.fspath(frames)
        if not text.lstrip().startswith(("{", "[")):
            with open(text, encoding="utf-8") as f:
                text = f.read()
        try:
            frames = json.loads(text)
        except ValueError as error:
            raise coray.ParseError(f"frames: {error}") from None
    defaults: Mapping[str, Any] = {}
    if isinstance(frames, Mapping):
        defaults = frames.get("defaults") or {}
        unknown = [k for k in frames if k not in ("defaults", "frames") and not str(k).startswith("_")]
        if unknown:
            invalid_argument(f"frames: unknown key {unknown[0]!r} (keys: defaults, frames)")
        frames = frames.get("frames", [])
    if not isinstance(frames, Sequence) or isinstance(frames, (str, bytes)):
        invalid_argument("frames is not a list of frame descriptions")
    out = []
    for i, frame in enumerate(frames):
        _worker.check_frame(i, frame)
        merged: dict[str, Any] = {}
        for key in set(defaults) | set(frame):
            a, b = defaults.get(key), frame.get(key)
            merged[key] = {**a, **b} if isinstance(a, Mapping) and isinstance(b, Mapping) else (b if key in frame else a)
        _worker.check_frame(i, merged)
        out.append(merged)
    return out


def _as_source(scene: Any, assets: Iterable[str]) -> SceneSource:
    if isinstance(scene, SceneSource):
        return scene
    if isinstance(scene, (bytes, bytearray, memoryview)):
        return SceneSource.from_bytes(bytes(scene))
    if isinstance(scene, (str, os.PathLike)):
        return SceneSource.from_file(scene, assets)
    invalid_argument(f"scene = {scene!r} is not a path, bytes or a coray.distributed.SceneSource")
    raise AssertionError  # unreachable


def _bar(progress: Progress, total: int, what: str) -> Callable[[int], None]:
    """A function to call with the count done: a tqdm bar (progress=True), the
    caller's callable(done, total), or nothing."""
    if progress is True:
        try:
            from tqdm import tqdm
        except ImportError:
            tqdm = None
        if tqdm is not None:
            bar = tqdm(total=total, desc=what, unit="task")

            def update(done: int) -> None:
                bar.update(done - bar.n)
                if done >= total:
                    bar.close()
            return update

        def text(done: int) -> None:
            print(f"\r{what}: {done}/{total}", end="\n" if done >= total else "", flush=True)
        return text
    if callable(progress):
        return lambda done: progress(done, total)
    return lambda done: None


def measure_task_overhead(client: Any, tasks: int = 200) -> float:
    """Seconds each task costs a worker beyond its work: `tasks` tasks that do nothing,
    run at once on every worker; their wall time times the worker count over tasks."""
    workers = max(1, len(client.scheduler_info()["workers"]))
    client.submit(_worker.noop, -1, pure=False).result()  # warm
    start = time.perf_counter()
    futures = client.map(_worker.noop, range(tasks), pure=False, key=[f"coray-noop-{uuid.uuid4().hex[:8]}-{i}"
                                                                      for i in range(tasks)])
    client.gather(futures)
    return (time.perf_counter() - start) * workers / tasks


@dataclass
class TiledReport:
    """What :meth:`ClusterScene.render_tiled` did: the tile side and count, the cost
    model that chose them (None when the tile was given), the workers, wall time."""

    width: int
    height: int
    tile: int
    tiles: int
    workers: int
    seconds: float
    model: Optional[CostModel]


class ClusterScene:
    """A scene loaded on every worker of a Dask client's cluster, once, until
    :meth:`close` (or the end of a ``with`` block).

    Args:
        client: a ``dask.distributed.Client``.
        scene: a scene file path, its bytes (a coray JSON scene), or a
            :class:`SceneSource` (``SceneSource.shared_path`` for a file the workers
            read themselves).
        assets: with a path, more files or folders (relative to the scene) to ship.

    The scene's files travel to each worker once, as a worker plugin; a worker loads
    the scene at its first task (on a device with the worker's thread count) and
    keeps it. Errors of the scene (a parse error naming the file and key) are raised
    here, by :meth:`describe`'s task, as the :class:`coray.Error` of one process.
    """

    def __init__(self, client: Any, scene: Any, assets: Iterable[str] = ()) -> None:
        _distributed()
        self.client = client
        self.source = _as_source(scene, assets)
        self.digest = self.source.digest
        self._plugin = _worker.ScenePlugin(self.source)
        client.register_plugin(self._plugin, name=self._plugin.name)
        self._open = True
        try:
            self.file = client.submit(_worker.describe, self.digest, pure=False,
                                      key=f"coray-describe-{self.digest}-{uuid.uuid4().hex[:8]}").result()
        except BaseException:
            self.close()
            raise
        self.settings = coray.RenderSettings(**{k: tuple(v) if isinstance(v, list) else v
                                                for k, v in self.file["settings"].items()})
        self.tonemap = coray.TonemapSettings(**self.file["tonemap"])

    # -- life ------------------------------------------------------------------------

    def close(self) -> None:
        """Unload the scene on every worker (the plugin's teardown)."""
        if getattr(self, "_open", False):
            self._open = False
            try:
                self.client.unregister_worker_plugin(self._plugin.name)
            except (KeyError, ValueError, OSError):
                pass

    def __enter__(self) -> "ClusterScene":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def workers(self) -> int:
        return max(1, len(self.client.scheduler_info()["workers"]))

    def _as_completed(self, futures: list[Any]) -> Any:
        # On this client's loop: distributed.as_completed would take the default
        # client's (the last one made), and wait forever with two clients in a process.
        return _distributed().as_completed(futures, with_results=True, loop=self.client.loop)

    def _key(self, kind: str) -> str:
        return f"coray-{kind}-{self.digest}-{uuid.uuid4().hex[:8]}"

    def _settings(self, frame: Mapping[str, Any]) -> coray.RenderSettings:
        fields = dict(frame.get("render") or {})
        for alias, name in _worker._SETTINGS_ALIASES.items():
            if alias in fields:
                fields[name] = fields.pop(alias)
        return dataclasses.replace(self.settings, **{k: v for k, v in fields.items() if k in ("width", "height")})

    # -- the cost model -----------------------------------------------------------------

    def cost_model(self, frame: Optional[Mapping[str, Any]] = None, probe_pixels: int = 16384,
                   overhead: Optional[float] = None) -> CostModel:
        """The cost model of a frame here: about probe_pixels pixels of the frame
        rendered on one worker as 64 x 64 windows spread over it (seconds per pixel) and
        the per-task overhead (measured with 100 no-op tasks unless given)."""
        frame = dict(frame or {})
        measured = self.client.submit(_worker.probe, self.digest, frame, probe_pixels, pure=False,
                                      key=self._key("probe")).result()
        if overhead is None:
            overhead = measure_task_overhead(self.client, 100)
        return CostModel(seconds_per_pixel=measured["seconds"] / measured["pixels"], task_overhead=overhead)

    # -- one large frame in tiles -------------------------------------------------------

    def submit_tiles(self, frame: Optional[Mapping[str, Any]] = None, tile: int = 256) -> list[Any]:
        """The futures of a frame's tiles (tile x tile windows on the 64-pixel grid,
        row-major), each giving (x, y, rgba): for callers that want Dask's own
        ``progress`` or ``as_completed``."""
        frame = dict(frame or {})
        if tile <= 0 or tile % GRID:
            invalid_argument(f"tile = {tile} is not a positive multiple of {GRID} (the renderer's tile grid)")
        s = self._settings(frame)
        key = self._key("tile")
        futures = []
        for y in range(0, s.height, tile):
            for x in range(0, s.width, tile):
                futures.append(self.client.submit(
                    _worker.render_window, self.digest, frame, x, y, min(tile, s.width - x),
                    min(tile, s.height - y), pure=False, key=f"{key}-{x}-{y}"))
        return futures

    def render_tiled(self, frame: Optional[Mapping[str, Any]] = None, *, width: Optional[int] = None,
                     height: Optional[int] = None, tile: Optional[int] = None, exr: Any = None,
                     png: Any = None, progress: Progress = None, model: Optional[CostModel] = None,
                     on_tile: Optional[Callable[[int, int, np.ndarray], Any]] = None,
                     device: Optional[coray.Device] = None) -> tuple[coray.Framebuffer, TiledReport]:
        """One frame in tiles across the cluster, assembled into one framebuffer here
        (bit-identical to :func:`coray.render` of the frame in one process), written
        once to exr and png (the scene's tone mapping) when given.

        frame: a frame description (:func:`load_frames`; default: the file's);
        width, height override its size. tile: the side (a multiple of 64); None asks
        the cost model (``model``, else measured now: :meth:`cost_model`). Tiles are
        copied in as they finish; ``on_tile(x, y, rgba)`` sees each; ``progress`` is
        True (a tqdm bar), a callable(done, total), or None.
        """
        frame = dict(frame or {})
        if width is not None or height is not None:
            frame["render"] = {**(frame.get("render") or {}), **({"width": width} if width else {}),
                               **({"height": height} if height else {})}
        start = time.perf_counter()
        s = self._settings(frame)
        if tile is None:
            model = model or self.cost_model(frame)
            tile = model.choose_tile(s.width, s.height, self.workers)
        futures = self.submit_tiles(frame, tile)
        fb = coray.Framebuffer(device or coray.Device(), s.width, s.height)
        rgba = fb.rgba
        update = _bar(progress, len(futures), "coray tiles")
        done = 0
        for _future, (x, y, pixels) in self._as_completed(futures):
            rgba[y:y + pixels.shape[0], x:x + pixels.shape[1]] = pixels
            done += 1
            update(done)
            if on_tile is not None:
                on_tile(x, y, pixels)
        if exr is not None:
            fb.write_exr(exr)
        if png is not None:
            fb.write_png(png, self.tonemap)
        report = TiledReport(s.width, s.height, tile, len(futures), self.workers, time.perf_counter() - start, model)
        return fb, report

    # -- frames -------------------------------------------------------------------------

    def iter_frames(self, frames: Any, progress: Progress = None) -> Iterator[tuple[int, np.ndarray]]:
        """Each frame of a sequence as (index, (height, width, 4) float32 RGBA), in the
        order they finish (one task a frame)."""
        descriptions = load_frames(frames)
        key = self._key("frame")
        futures = [self.client.submit(_worker.render_frame, self.digest, i, f, pure=False, key=f"{key}-{i}")
                   for i, f in enumerate(descriptions)]
        update = _bar(progress, len(futures), "coray frames")
        done = 0
        try:
            for _future, (index, rgba) in self._as_completed(futures):
                done += 1
                update(done)
                yield index, rgba
        finally:
            for f in futures:
                f.cancel()

    def render_frames(self, frames: Any, output: Optional[str] = None, progress: Progress = None,
                      device: Optional[coray.Device] = None) -> dict[int, Any]:
        """Render a frame sequence; each frame written as it arrives to its ``output``
        (or the output pattern given here, e.g. ``"out/frame_{index:04d}.png"``;
        ``.exr`` and ``.png`` by extension). Returns index -> the path written, or the
        RGBA array where a frame has no output."""
        descriptions = load_frames(frames)
        device = device or coray.Device()
        results: dict[int, Any] = {}
        for index, rgba in self.iter_frames(descriptions, progress):
            pattern = descriptions[index].get("output") or output
            if pattern is None:
                results[index] = rgba
                continue
            path = pattern.format(index=index)
            os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
            fb = coray.Framebuffer(device, rgba.shape[1], rgba.shape[0])
            fb.rgba[...] = rgba
            if path.lower().endswith(".exr"):
                fb.write_exr(path)
            else:
                fb.write_png(path, self.tonemap)
            fb.release()
            results[index] = path
        return results

    # -- illuminance --------------------------------------------------------------------

    def illuminance(self, points: Any, normals: Any, seed: int = 0, chunk: Optional[int] = None,
                    frame: Optional[Mapping[str, Any]] = None, progress: Progress = None) -> np.ndarray:
        """Lux at N sensors ((N, 3) points and normals), in chunks of `chunk` sensors
        (default: 4 chunks a worker, at least 1024 sensors); bit-identical to
        ``scene.illuminance(points, normals, seed)`` in one process. frame: a
        description whose instances, lights and daylight apply (cameras do not)."""
        p = np.ascontiguousarray(points, dtype=np.float32)
        n = np.ascontiguousarray(normals, dtype=np.float32)
        if p.ndim != 2 or p.shape[1:] != (3,) or p.shape != n.shape:
            invalid_argument(f"points {p.shape} and normals {n.shape} must both be (N, 3)")
        count = len(p)
        chunk = chunk or max(1024, math.ceil(count / (4 * self.workers)))
        key = self._key("lux")
        frame = dict(frame or {})
        futures = [self.client.submit(_worker.illuminance_chunk, self.digest, frame, p[i:i + chunk],
                                      n[i:i + chunk], seed, i, pure=False, key=f"{key}-{i}")
                   for i in range(0, count, chunk)]
        out = np.empty(count, dtype=np.float32)
        update = _bar(progress, len(futures), "coray lux")
        for done, (_f, (first, lux)) in enumerate(self._as_completed(futures), 1):
            out[first:first + len(lux)] = lux
            update(done)
        return out

    def daylight_series(self, daylights: Sequence[Mapping[str, Any]], points: Any, normals: Any, seed: int = 0,
                        chunk: Optional[int] = None, progress: Progress = None) -> np.ndarray:
        """Lux at N sensors for each of T daylights (:class:`coray.Daylight` fields,
        plus ``sun``/``sky`` switches): a (T, N) float32 array. The sensors travel to
        each worker once (scattered); the times go in chunks of `chunk` (default: 4
        chunks a worker)."""
        p = np.ascontiguousarray(points, dtype=np.float32)
        n = np.ascontiguousarray(normals, dtype=np.float32)
        if p.ndim != 2 or p.shape[1:] != (3,) or p.shape != n.shape:
            invalid_argument(f"points {p.shape} and normals {n.shape} must both be (N, 3)")
        times = [dict(d) if not dataclasses.is_dataclass(d) else dataclasses.asdict(d) for d in daylights]
        for d in times:
            for k, v in list(d.items()):
                if isinstance(v, tuple):
                    d[k] = list(v)
        chunk = chunk or max(1, math.ceil(len(times) / (4 * self.workers)))
        p_future, n_future = self.client.scatter([p, n], broadcast=False)
        key = self._key("daylight")
        futures = [self.client.submit(_worker.daylight_chunk, self.digest, i, times[i:i + chunk], p_future,
                                      n_future, seed, pure=False, key=f"{key}-{i}")
                   for i in range(0, len(times), chunk)]
        out = np.empty((len(times), len(p)), dtype=np.float32)
        update = _bar(progress, len(futures), "coray daylight")
        for done, (_f, (first, lux)) in enumerate(self._as_completed(futures), 1):
            out[first:first + len(lux)] = lux
            update(done)
        return out


def render_tiled(client: Any, scene: Any, **kwargs: Any) -> tuple[coray.Framebuffer, TiledReport]:
    """:meth:`ClusterScene.render_tiled` of a scene opened for this call."""
    with ClusterScene(client, scene) as cs:
        return cs.render_tiled(**kwargs)


def render_frames(client: Any, scene: Any, frames: Any, **kwargs: Any) -> dict[int, Any]:
    """:meth:`ClusterScene.render_frames` of a scene opened for this call."""
    with ClusterScene(client, scene) as cs:
        return cs.render_frames(frames, **kwargs)


def illuminance(client: Any, scene: Any, points: Any, normals: Any, **kwargs: Any) -> np.ndarray:
    """:meth:`ClusterScene.illuminance` of a scene opened for this call."""
    with ClusterScene(client, scene) as cs:
        return cs.illuminance(points, normals, **kwargs)


def daylight_series(client: Any, scene: Any, daylights: Sequence[Mapping[str, Any]], points: Any, normals: Any,
                    **kwargs: Any) -> np.ndarray:
    """:meth:`ClusterScene.daylight_series` of a scene opened for this call."""
    with ClusterScene(client, scene) as cs:
        return cs.daylight_series(daylights, points, normals, **kwargs)
