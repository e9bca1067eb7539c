"""What runs on a Dask worker: the scene plugin (the scene's files, received once per
worker), the per-worker cache of loaded scenes, frame descriptions applied to a loaded
scene, and the task functions (windows of a frame, frames, illuminance chunks, daylight
chunks, the probe of the cost model).

Every task function takes the scene's digest, never the scene: the files reach each
worker once, with the plugin (and any worker that joins later, or is restarted after
a crash, gets them from the scheduler the same way). The first task on a worker loads
the scene on a device with the worker's thread count and keeps it loaded; later tasks
reuse it. Errors are coray's own exceptions (picklable, carrying status and message).
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import shutil
import tempfile
import threading
import time
import uuid
from typing import Any, Mapping, Optional

import numpy as np

import coray
from coray.errors import invalid_argument

from coray.distributed._source import SceneSource

try:  # the plugin base class; the task functions need only coray
    from distributed import WorkerPlugin
except ImportError:  # pragma: no cover - coray.distributed needs distributed anyway
    WorkerPlugin = object  # type: ignore[assignment,misc]


_SOURCES: dict[str, SceneSource] = {}     # digest -> files, set by the plugin
_PLUGINS: dict[str, set[str]] = {}        # digest -> names of the plugins that hold it
_SCENES: dict[str, "_Entry"] = {}         # digest -> the loaded scene
_REGISTRY_LOCK = threading.Lock()


class ScenePlugin(WorkerPlugin):  # type: ignore[misc,valid-type]
    """Carries a :class:`SceneSource` to every worker (pickled once per worker by
    ``Client.register_plugin``); setup only stores it, the first task loads it."""

    def __init__(self, source: SceneSource) -> None:
        self.source = source
        # One name per ClusterScene: two open on the same scene share its loaded copy,
        # which goes when the last of them closes.
        self.name = f"coray-scene-{source.digest}-{uuid.uuid4().hex[:8]}"

    def setup(self, worker: Any = None) -> None:
        with _REGISTRY_LOCK:
            _SOURCES[self.source.digest] = self.source
            _PLUGINS.setdefault(self.source.digest, set()).add(self.name)

    def teardown(self, worker: Any = None) -> None:
        with _REGISTRY_LOCK:
            holders = _PLUGINS.get(self.source.digest, set())
            holders.discard(self.name)
            if holders:
                return
            _PLUGINS.pop(self.source.digest, None)
        forget(self.source.digest)


def forget(digest: str) -> None:
    """Unload a scene and drop its files from this process."""
    with _REGISTRY_LOCK:
        _SOURCES.pop(digest, None)
        entry = _SCENES.pop(digest, None)
    if entry is not None:
        with entry.lock:
            entry.close()


def _worker_threads() -> Optional[int]:
    try:
        from distributed import get_worker
        return int(get_worker().state.nthreads)
    except (ImportError, ValueError, AttributeError):
        return None


class _Entry:
    """One scene loaded on this worker, in the state of the last frame applied: the
    file's scene (patch_key None) or one with instance/light changes, with or without
    a daylight (its sun light id and key)."""

    def __init__(self, source: SceneSource) -> None:
        self.source = source
        self.lock = threading.RLock()
        self.device = coray.Device(threads=_worker_threads())
        if source.path is None:
            self.folder = tempfile.mkdtemp(prefix=f"coray-scene-{source.digest}-")
            for name, data in source.files.items():
                full = os.path.join(self.folder, *name.split("/"))
                os.makedirs(os.path.dirname(full), exist_ok=True)
                with open(full, "wb") as f:
                    f.write(data)
            self.main_path = os.path.join(self.folder, *source.main.split("/"))
        else:
            self.folder = None
            self.main_path = source.path
        self.loaded: Optional[coray.LoadedScene] = None
        self.patch_key: Optional[str] = None
        self.daylight_key: Optional[str] = None
        self.sun_id: Optional[int] = None
        self.loads = 0
        self._load(None, {})
        assert self.loaded is not None
        self.file_settings = self.loaded.settings
        self.file_tonemap = self.loaded.tonemap
        self.file_camera = self.loaded.camera.params

    def _load(self, patch_key: Optional[str], patch: Mapping[str, Any]) -> None:
        path = self.main_path
        written = None
        if patch:
            text = patch_scene(self.source.main_bytes(), patch)
            written = os.path.join(os.path.dirname(self.main_path),
                                   f".coray-frame-{hashlib.sha256(text).hexdigest()[:12]}-{os.getpid()}.json")
            with open(written, "wb") as f:
                f.write(text)
            path = written
        try:
            loaded = coray.load_scene(path, device=self.device)
        finally:
            if written is not None:
                os.unlink(written)
        if self.loaded is not None:
            self.loaded.close()
        self.loaded = loaded
        self.patch_key = patch_key
        self.daylight_key = None
        self.sun_id = None
        self.loads += 1

    def apply(self, frame: Mapping[str, Any]) -> None:
        """Bring the scene into the state a frame describes (instances, lights,
        daylight); call with the lock held."""
        patch = {k: frame[k] for k in ("instances", "lights") if frame.get(k)}
        if patch and not self.source.is_json:
            invalid_argument("instance and light changes need a coray JSON scene (.json); "
                             f"{self.source.main} is not one")
        patch_key = json.dumps(patch, sort_keys=True) if patch else None
        daylight = frame.get("daylight")
        daylight_key = json.dumps(daylight, sort_keys=True) if daylight else None
        if self.daylight_key is not None and daylight_key is None:
            self._load(patch_key, patch)  # the sky and sun go: the file's own state again
        elif patch_key != self.patch_key:
            if self.patch_key != "<unknown>" and in_place_patch(self.source.main_bytes(), patch):
                self._apply_in_place(patch_key, patch)
            else:
                self._load(patch_key, patch)
        if daylight_key is not None and daylight_key != self.daylight_key:
            try:
                self._set_daylight(daylight)
            except BaseException:
                # Half changed (the old sun gone, say): the next frame loads afresh.
                self.patch_key = self.daylight_key = "<unknown>"
                raise
            self.daylight_key = daylight_key

    def _apply_in_place(self, patch_key: Optional[str], patch: Mapping[str, Any]) -> None:
        """Bring the loaded scene to the file's transforms and lights with `patch`
        merged in, without loading it again: a probe of the patched file (its meshes
        as unit boxes, no materials, textures or environment) is loaded, which parses
        every transform and light as a load does, and each instance's transform and
        each of the file's lights is copied from it (coray_scene_get_instance /
        coray_scene_get_light), then one commit rebuilds the top level only."""
        assert self.loaded is not None
        text = probe_scene(self.source.main_bytes(), patch)
        written = os.path.join(os.path.dirname(self.main_path),
                               f".coray-probe-{hashlib.sha256(text).hexdigest()[:12]}-{os.getpid()}.json")
        with open(written, "wb") as f:
            f.write(text)
        try:
            probe = coray.load_scene(written, device=self.device)
        finally:
            os.unlink(written)
        scene = self.loaded.scene
        try:
            self.patch_key = "<unknown>"  # until every change is in: a failure reloads next time
            info = probe.scene.info
            for i in range(info.instance_count):
                target = scene.instance(i)
                target.transform = probe.scene.instance(i).transform
                if target is not scene.instances.get(i):
                    target.release()
            for j in range(len(json.loads(text).get("lights", []))):
                source, target = probe.scene.light(j), scene.light(j)
                target.params = source.params
                source.release()
                if target is not scene.lights.get(j):
                    target.release()
            scene.commit()
            self.patch_key = patch_key
        finally:
            probe.close()

    def _set_daylight(self, daylight: Mapping[str, Any]) -> None:
        assert self.loaded is not None
        fields = dict(daylight)
        want_sun = bool(fields.pop("sun", True))
        want_sky = bool(fields.pop("sky", True))
        dl = _dataclass_from("daylight", coray.Daylight, fields)
        scene = self.loaded.scene
        if self.sun_id is not None:
            scene.detach_light(self.sun_id)
            self.sun_id = None
        if want_sun:
            self.sun_id = scene.attach_light(coray.Light.sun(self.device, dl))
        if want_sky:
            scene.set_sky(dl)
        scene.commit()

    def close(self) -> None:
        if self.loaded is not None:
            self.loaded.close()
            self.loaded = None
        if not self.device.released:
            self.device.release()
        if self.folder is not None:
            shutil.rmtree(self.folder, ignore_errors=True)


def entry(digest: str) -> _Entry:
    """The loaded scene of digest on this worker, loaded by the first task that asks."""
    with _REGISTRY_LOCK:
        found = _SCENES.get(digest)
        if found is not None:
            return found
        source = _SOURCES.get(digest)
        if source is None:
            raise coray.InvalidOperation(
                f"scene {digest} is not registered on this worker (open it with "
                "coray.distributed.ClusterScene before submitting its tasks)")
        made = _Entry(source)
        _SCENES[digest] = made
        return made


# -- frame descriptions --------------------------------------------------------------

_CAMERA_ALIASES = {"fov": "vertical_fov_degrees"}
_SETTINGS_ALIASES = {"spp": "samples_per_pixel", "aa": "aa_mode"}
FRAME_KEYS = ("camera", "render", "instances", "lights", "daylight", "output", "_comment")


def _dataclass_from(what: str, cls: Any, fields: Mapping[str, Any], base: Any = None,
                    aliases: Mapping[str, str] = {}) -> Any:
    names = {f.name for f in dataclasses.fields(cls)}
    values = {}
    for key, value in fields.items():
        name = aliases.get(key, key)
        if name not in names:
            invalid_argument(f"{what}: unknown field {key!r} (fields: {', '.join(sorted(names | set(aliases)))})")
        values[name] = tuple(value) if isinstance(value, list) else value
    return dataclasses.replace(base if base is not None else cls(), **values)


def check_frame(index: int, frame: Any) -> None:
    """InvalidArgument for a frame that is not a description (keys named)."""
    if not isinstance(frame, Mapping):
        invalid_argument(f"frame {index} is {type(frame).__name__}, not an object")
    unknown = [k for k in frame if k not in FRAME_KEYS and not str(k).startswith("_")]
    if unknown:
        invalid_argument(f"frame {index}: unknown key {unknown[0]!r} (keys: {', '.join(FRAME_KEYS[:-1])})")


def frame_camera(e: _Entry, frame: Mapping[str, Any]) -> coray.Camera:
    params = _dataclass_from("camera", coray.CameraParams, frame.get("camera") or {}, e.file_camera,
                             _CAMERA_ALIASES)
    return coray.Camera(e.device, params)


def frame_settings(e: _Entry, frame: Mapping[str, Any]) -> coray.RenderSettings:
    return _dataclass_from("render", coray.RenderSettings, frame.get("render") or {}, e.file_settings,
                           _SETTINGS_ALIASES)


def patch_scene(text: bytes, patch: Mapping[str, Any]) -> bytes:
    """A coray JSON scene with a frame's instance and light changes merged in:
    ``instances`` maps an index into the file's ``instances`` (or an instance's
    ``name``, or the name of a mesh placed once by its own ``transform``) to the keys
    to set; ``lights`` maps an index into ``lights`` to the keys to set."""
    data = json.loads(text)
    instances = data.get("instances", [])
    meshes = data.get("meshes", [])
    named = {m.get("mesh") for m in instances}
    for key, change in (patch.get("instances") or {}).items():
        if not isinstance(change, Mapping):
            invalid_argument(f"instances[{key!r}] is not an object of instance keys")
        target = None
        if str(key).isdigit():
            i = int(key)
            if i >= len(instances):
                invalid_argument(f"instance {i} is not in the scene ({len(instances)} instances)")
            target = instances[i]
        else:
            target = next((m for m in instances if m.get("name") == key), None)
            if target is None:
                mesh = next((m for m in meshes if m.get("name") == key), None)
                if mesh is None or key in named:
                    invalid_argument(f"instance {key!r} names no instance, and no mesh placed by its own "
                                     "transform, of the scene")
                target = mesh
        target.update(change)
    lights = data.get("lights", [])
    for key, change in (patch.get("lights") or {}).items():
        if not str(key).isdigit() or int(key) >= len(lights):
            invalid_argument(f"light {key!r} is not an index of the scene's {len(lights)} lights")
        if not isinstance(change, Mapping):
            invalid_argument(f"lights[{key!r}] is not an object of light keys")
        lights[int(key)].update(change)
    return json.dumps(data).encode("utf-8")


def in_place_patch(text: bytes, patch: Mapping[str, Any]) -> bool:
    """Whether the loaded scene can take `patch` (and drop the previous one) in place:
    no mesh is ``optional``, instance changes touch only ``transform``, light changes leave a light's ``type``
    and ``ies`` photometry as the file has them (a goniometric light keeps its
    photometry through coray_light_set)."""
    if any(set(change) - {"transform"} for change in (patch.get("instances") or {}).values()
           if isinstance(change, Mapping)):
        return False
    data = json.loads(text)
    if any(m.get("optional") for m in data.get("meshes", [])):
        return False  # a missing optional mesh shifts the ids; the probe would have it
    lights = data.get("lights", [])
    for key, change in (patch.get("lights") or {}).items():
        if not isinstance(change, Mapping) or not str(key).isdigit() or int(key) >= len(lights):
            return False  # patch_scene reports it
        base = lights[int(key)]
        if any(k in change and change[k] != base.get(k) for k in ("type", "ies")):
            return False
    return True


def probe_scene(text: bytes, patch: Mapping[str, Any]) -> bytes:
    """The patched scene (patch_scene) reduced to what places instances and defines
    lights: each mesh a unit box keeping its name and transform, the instances
    without materials, the lights whole; no materials, textures, environment,
    daylight or camera. Loading it assigns the instance and light ids of the file."""
    data = json.loads(patch_scene(text, patch))
    probe: dict[str, Any] = {k: data[k] for k in ("format", "version") if k in data}
    probe["meshes"] = [{**{k: m[k] for k in ("name", "transform") if k in m},
                        "box": {"min": [0, 0, 0], "max": [1, 1, 1]}} for m in data.get("meshes", [])]
    if "instances" in data:
        probe["instances"] = [{k: i[k] for k in ("mesh", "name", "transform") if k in i}
                              for i in data["instances"]]
    if "lights" in data:
        probe["lights"] = data["lights"]
    return json.dumps(probe).encode("utf-8")


# -- tasks ---------------------------------------------------------------------------

def describe(digest: str) -> dict[str, Any]:
    """The file's render settings, tone mapping and camera, as plain data."""
    e = entry(digest)
    return {"settings": dataclasses.asdict(e.file_settings), "tonemap": dataclasses.asdict(e.file_tonemap),
            "camera": dataclasses.asdict(e.file_camera)}


def render_window(digest: str, frame: Mapping[str, Any], x: int, y: int, width: int,
                  height: int) -> tuple[int, int, np.ndarray]:
    """Pixels [x, x + width) x [y, y + height) of the frame (the frame's size from its
    settings) as an (height, width, 4) float32 array."""
    e = entry(digest)
    with e.lock:
        e.apply(frame)
        camera = frame_camera(e, frame)
        settings = frame_settings(e, frame).window(x, y)
        assert e.loaded is not None
        fb = coray.Framebuffer(e.device, width, height)
        try:
            coray.render(e.loaded.scene, camera, fb, settings)
            rgba = np.array(fb.rgba, dtype=np.float32, copy=True)
        finally:
            fb.release()
            camera.release()
    return x, y, rgba


def render_frame(digest: str, index: int, frame: Mapping[str, Any]) -> tuple[int, np.ndarray]:
    """One whole frame as an (height, width, 4) float32 array."""
    e = entry(digest)
    with e.lock:
        e.apply(frame)
        settings = frame_settings(e, frame)
        camera = frame_camera(e, frame)
        assert e.loaded is not None
        try:
            fb, _stats = coray.render(e.loaded.scene, camera, None, settings)
            rgba = np.array(fb.rgba, dtype=np.float32, copy=True)
            fb.release()
        finally:
            camera.release()
    return index, rgba


def illuminance_chunk(digest: str, frame: Mapping[str, Any], points: np.ndarray, normals: np.ndarray,
                      seed: int, first_index: int) -> tuple[int, np.ndarray]:
    """Lux at a chunk of sensors whose first is sensor first_index of the whole set."""
    e = entry(digest)
    with e.lock:
        e.apply(frame)
        assert e.loaded is not None
        lux = e.loaded.scene.illuminance(points, normals, seed=seed, first_index=first_index)
    return first_index, lux


def daylight_chunk(digest: str, first_time: int, daylights: list[Mapping[str, Any]], points: np.ndarray,
                   normals: np.ndarray, seed: int) -> tuple[int, np.ndarray]:
    """Lux at every sensor for each daylight of a chunk: (len(daylights), N)."""
    e = entry(digest)
    out = np.empty((len(daylights), len(points)), dtype=np.float32)
    with e.lock:
        for i, daylight in enumerate(daylights):
            e.apply({"daylight": daylight})
            assert e.loaded is not None
            out[i] = e.loaded.scene.illuminance(points, normals, seed=seed)
    return first_time, out


def probe(digest: str, frame: Mapping[str, Any], pixels: int) -> dict[str, float]:
    """The cost model's measurement: about `pixels` pixels of the frame at its own
    resolution, as 64 x 64 windows spread evenly over its tile grid (so that coherence
    and detail are those of the real tiles), timed after the scene is loaded."""
    e = entry(digest)
    with e.lock:
        e.apply(frame)
        settings = frame_settings(e, frame)
        columns, rows = -(-settings.width // 64), -(-settings.height // 64)
        count = max(1, min(columns * rows, pixels // 4096))
        picks = sorted({int((k + 0.5) * columns * rows / count) for k in range(count)})
        camera = frame_camera(e, frame)
        assert e.loaded is not None
        seconds = 0.0
        done = 0
        try:
            for index in picks:
                x, y = 64 * (index % columns), 64 * (index // columns)
                w, h = min(64, settings.width - x), min(64, settings.height - y)
                fb = coray.Framebuffer(e.device, w, h)
                start = time.perf_counter()
                coray.render(e.loaded.scene, camera, fb, settings.window(x, y))
                seconds += time.perf_counter() - start
                done += w * h
                fb.release()
        finally:
            camera.release()
    return {"seconds": seconds, "pixels": float(done)}


def noop(i: int) -> int:
    """A task that does nothing: the per-task overhead's measurement."""
    return i
