"""Scene: attached instances, a top-level kd-tree over them, and the ray queries."""
from __future__ import annotations

import math
import threading
from dataclasses import dataclass
from typing import Any, Iterable, Mapping, Optional

import numpy as np

from coray._ffi import ffi, lib
from coray._handle import Handle
from coray._values import enum_or_int, scalar, uint32, vector
from coray.daylight import daylight_desc
from coray.device import Device
from coray.errors import check, invalid_argument
from coray.geometry import BuildQuality, build_quality_value
from coray.instance import Instance
from coray.light import Light
from coray.rays import (HIT_DTYPE, MISS_RECORD, RAY_DTYPE, Hit, RayLike, as_ray_array,
                        hit_from_bytes, make_rays, pack_ray, rays_from)
from coray.texture import Texture

DEFAULT: int = lib.CORAY_SCENE_DEFAULT
ROBUST: int = lib.CORAY_SCENE_ROBUST
DYNAMIC: int = lib.CORAY_SCENE_DYNAMIC
FAST_TRIANGLES: int = lib.CORAY_SCENE_FAST_TRIANGLES
#: The largest vertex coordinate magnitude a geometry accepts (2^60, coray.h).
MAX_COORDINATE: float = float(lib.CORAY_MAX_COORDINATE)

#: Packet widths of coray_intersect4/8/16, with the alignment each packet needs.
PACKET_WIDTHS: tuple[int, ...] = (4, 8, 16)
#: The alignment coray.h documents for CorayRayN/CorayHitN (checked at import).
PACKET_ALIGNMENT: dict[int, int] = {4: 16, 8: 32, 16: 64}

for _width, _alignment in PACKET_ALIGNMENT.items():
    for _kind in ("Ray", "Hit"):
        if ffi.alignof(f"Coray{_kind}{_width}") != _alignment:
            raise ImportError(f"coray: Coray{_kind}{_width} has alignment "
                              f"{ffi.alignof(f'Coray{_kind}{_width}')} in the cffi module, "
                              f"coray.h documents {_alignment}")


def _sensor_array(value: Any, name: str) -> np.ndarray:
    """An (N, 3) C-contiguous float32 array: value itself when it is one (no copy)."""
    if isinstance(value, np.ndarray) and value.dtype == np.float32 and value.flags.c_contiguous:
        array = value
    else:
        try:
            array = np.ascontiguousarray(value, dtype=np.float32)
        except (TypeError, ValueError):
            invalid_argument(f"{name} is not an (N, 3) array of numbers")
    if array.ndim != 2 or array.shape[1] != 3:
        invalid_argument(f"{name} has shape {array.shape}, expected (N, 3)")
    return array


@dataclass(frozen=True)
class SceneInfo:
    """CoraySceneInfo: statistics of a scene's committed state."""

    instance_count: int
    triangle_count: int
    bounds_lo: tuple[float, float, float]
    bounds_hi: tuple[float, float, float]
    top_node_count: int
    top_depth: int
    top_build_seconds: float
    commit_count: int
    committed: bool
    flags: int
    #: The level the committed top-level tree was built with: the scene's
    #: build_quality, or LOW under DYNAMIC (LOW before the first commit).
    top_build_quality: BuildQuality | int


class HitList(list):
    """The hits of :meth:`Scene.intersect_all`, nearest first. ``total_count`` is the
    number the library found, which exceeds ``len()`` when capacity cut the list."""

    total_count: int

    @property
    def truncated(self) -> bool:
        """Whether more hits were found than the list holds."""
        return self.total_count > len(self)


class _Scratch(threading.local):
    """Per-thread CorayRay/CorayHit buffers of the single-ray queries."""

    def __init__(self) -> None:
        self.ray = ffi.new("CorayRay *")
        self.hit = ffi.new("CorayHit *")
        self.flag = ffi.new("int32_t *")
        self.ray_bytes = ffi.buffer(self.ray)
        self.hit_bytes = ffi.buffer(self.hit)
        # One attribute read gives the single-ray query all it needs.
        self.intersect1 = (self.ray, self.hit, self.ray_bytes, self.hit_bytes)


_scratch = _Scratch()


def aligned_new(c_type: str, alignment: int, *, count: Optional[int] = None,
                force_fallback: bool = False) -> tuple[Any, Any]:
    """A zeroed ``c_type *`` whose address is a multiple of alignment.

    ffi.new() aligns to the type's alignment only as far as the allocator does
    (CPython's gives 16 bytes, so CorayRay16 is often 32 bytes off 64). The address
    is checked; when it is not aligned, a char buffer is over-allocated by alignment
    bytes and the pointer moved up. With count (> 0), the pointer is to the first of
    count zeroed elements (an array: ``ffi.buffer(pointer, count * ffi.sizeof(c_type))``
    covers it). Returns (pointer, owner): keep owner alive as long as pointer is used.
    """
    size = ffi.sizeof(c_type) * (1 if count is None else count)
    if not force_fallback:
        pointer = ffi.new(c_type + " *") if count is None else ffi.new(c_type + "[]", count)
        if int(ffi.cast("uintptr_t", pointer)) % alignment == 0:
            return (pointer, pointer) if count is None else (ffi.cast(c_type + " *", pointer), pointer)
    raw = ffi.new("char[]", size + alignment)
    offset = -int(ffi.cast("uintptr_t", raw)) % alignment
    return ffi.cast(c_type + " *", raw + offset), raw


class Scene(Handle):
    """A scene (``coray_scene_create``): instances attached to it and the top-level
    tree built over them at :meth:`commit`; all ray queries run on a scene.

    Args:
        device: the owning device.
        flags: CoraySceneFlags bits (:data:`ROBUST`, :data:`DYNAMIC`,
            :data:`FAST_TRIANGLES`).
        robust: set the ROBUST flag (the watertight triangle test, which is the
            default anyway).
        fast_triangles: set the FAST_TRIANGLES flag (Wald's projection test, which
            may let rays through shared edges; see coray.h).
        dynamic: set the DYNAMIC flag (top-level tree built for build speed, at
            BuildQuality.LOW whatever :attr:`build_quality` says).
        build_quality: the top-level tree's :class:`coray.BuildQuality` (default
            MEDIUM), as for :attr:`build_quality`.

    Queries need a committed scene (else InvalidOperation, "... not committed")
    and may run from many threads at once; a query racing a commit raises
    InvalidOperation. A bad ray never fails: it misses.
    """

    _C_TYPE = "CorayScene"

    def __init__(self, device: Device, flags: int = DEFAULT, *, robust: bool = False,
                 dynamic: bool = False, fast_triangles: bool = False, build_quality: Optional[BuildQuality | str | int] = None) -> None:
        super().__init__()
        if not isinstance(device, Device):
            invalid_argument(f"device = {device!r} is not a coray.Device")
        out = ffi.new("CorayScene *")
        check(lib.coray_scene_create(device.handle, out))
        self._adopt(out[0])
        self.device: Device = device
        self._instances: dict[int, Instance] = {}
        self._lights: dict[int, Light] = {}
        self._flags = DEFAULT
        flags = (int(flags) | (ROBUST if robust else 0) | (DYNAMIC if dynamic else 0)
                 | (FAST_TRIANGLES if fast_triangles else 0))
        if flags:
            self.flags = flags
        if build_quality is not None:
            self.build_quality = build_quality

    @classmethod
    def _adopt_raw(cls, device: Device, raw: Any) -> "Scene":
        """A Scene owning the reference a CONSTRUCTOR (coray_scene_load) returned. Its
        instances and lights live inside the C scene; :attr:`instances` and
        :attr:`lights` list only those attached from Python."""
        scene = cls.__new__(cls)
        Handle.__init__(scene)
        scene._adopt(raw)
        scene.device = device
        scene._instances = {}
        scene._lights = {}
        scene._flags = DEFAULT
        return scene

    # -- building -----------------------------------------------------------------

    @property
    def flags(self) -> int:
        """The pending CoraySceneFlags; setting calls coray_scene_set_flags(),
        effective at the next commit."""
        return self._flags

    @flags.setter
    def flags(self, flags: int) -> None:
        check(lib.coray_scene_set_flags(self._ptr, int(flags) & 0xFFFFFFFF))
        self._flags = int(flags)

    def _set_flag(self, bit: int, on: bool) -> None:
        self.flags = (self._flags | bit) if on else (self._flags & ~bit)

    @property
    def robust(self) -> bool:
        """The ROBUST flag: the watertight triangle test (Woop, Benthin, Wald 2013),
        which a scene uses unless :attr:`fast_triangles` is set; kept for code written
        when it was not the default."""
        return bool(self._flags & ROBUST)

    @robust.setter
    def robust(self, on: bool) -> None:
        self._set_flag(ROBUST, on)

    @property
    def fast_triangles(self) -> bool:
        """The FAST_TRIANGLES flag: Wald's projection test instead of the watertight
        one (about 10% of rays aimed exactly at a shared edge pass through; 48 more
        bytes a triangle). Cannot be combined with :attr:`robust` (InvalidArgument)."""
        return bool(self._flags & FAST_TRIANGLES)

    @fast_triangles.setter
    def fast_triangles(self, on: bool) -> None:
        self._set_flag(FAST_TRIANGLES, on)

    @property
    def dynamic(self) -> bool:
        """The DYNAMIC flag: instances move often; the top-level tree is built at
        BuildQuality.LOW whatever :attr:`build_quality` says."""
        return bool(self._flags & DYNAMIC)

    @dynamic.setter
    def dynamic(self, on: bool) -> None:
        self._set_flag(DYNAMIC, on)

    @property
    def build_quality(self) -> BuildQuality | int:
        """The pending :class:`coray.BuildQuality` of the top-level tree over the
        instances (default MEDIUM; coray_scene_get_build_quality()); the geometries'
        trees have their own (:attr:`coray.Geometry.build_quality`). Setting calls
        coray_scene_set_build_quality() with a BuildQuality, its name or an int; it
        takes effect at the next :meth:`commit`, which builds the top level at this
        level, or at LOW while :attr:`dynamic` is set (``info.top_build_quality``
        tells which). DYNAMIC does not change what this reads.

        Raises InvalidArgument for a value that is not a build quality (the previous
        one stays) or a dead handle.
        """
        out = ffi.new("CorayBuildQuality *")
        check(lib.coray_scene_get_build_quality(self._ptr, out))
        return enum_or_int(int(out[0]), BuildQuality)

    @build_quality.setter
    def build_quality(self, quality: BuildQuality | str | int) -> None:
        check(lib.coray_scene_set_build_quality(self._ptr, build_quality_value(quality)))

    def attach(self, instance: Instance) -> int:
        """coray_scene_attach_instance(): add an instance (the scene keeps it) and
        return its id in this scene, reported in hits as instance_id (the lowest id
        not in use). One instance may be attached more than once.

        Raises InvalidArgument for dead handles or another device's instance.
        """
        if not isinstance(instance, Instance):
            invalid_argument(f"instance = {instance!r} is not a coray.Instance")
        out = ffi.new("uint32_t *")
        check(lib.coray_scene_attach_instance(self._ptr, instance.handle, out))
        self._instances[int(out[0])] = instance
        return int(out[0])

    def detach(self, instance_id: int) -> None:
        """coray_scene_detach_instance(): remove the attachment with this id (the id
        may be reused); effective at the next commit.

        Raises InvalidArgument for an id not attached.
        """
        check(lib.coray_scene_detach_instance(self._ptr, int(instance_id) & 0xFFFFFFFF))
        self._instances.pop(int(instance_id), None)

    @property
    def instances(self) -> Mapping[int, Instance]:
        """The attached instances by attachment id (a copy): those attached from
        Python (:meth:`instance` reaches the others, e.g. a loaded scene's)."""
        return dict(self._instances)

    def instance(self, instance_id: int) -> Instance:
        """coray_scene_get_instance(): the instance attached with this id, also one
        the scene was loaded with (ids in file order from 0): the attached object for
        one attached from Python (while it is not released), else an :class:`Instance`
        on a new handle; setting its :attr:`~Instance.transform` or
        :attr:`~Instance.material` shows at the next :meth:`commit` of every scene
        holding it. Raises InvalidArgument for an id not attached."""
        known = self._instances.get(int(instance_id))
        if known is not None and not known.released:
            return known
        out = ffi.new("CorayInstance *")
        check(lib.coray_scene_get_instance(self._ptr, int(instance_id) & 0xFFFFFFFF, out))
        return Instance._adopt_raw(self.device, out[0])

    def attach_light(self, light: Light) -> int:
        """coray_scene_attach_light(): add a light (the scene keeps it); it lights the
        scene from the next commit. Returns its id in this scene, for
        :meth:`detach_light`. A light may light several scenes, and one scene once.

        Raises InvalidArgument for dead handles, another device's light, or a light
        already attached to this scene.
        """
        if not isinstance(light, Light):
            invalid_argument(f"light = {light!r} is not a coray.Light")
        out = ffi.new("uint32_t *")
        check(lib.coray_scene_attach_light(self._ptr, light.handle, out))
        self._lights[int(out[0])] = light
        return int(out[0])

    def detach_light(self, light_id: int) -> None:
        """coray_scene_detach_light(): remove the light with this id from the next
        commit on (the id may be reused). Raises InvalidArgument for an id not attached."""
        check(lib.coray_scene_detach_light(self._ptr, int(light_id) & 0xFFFFFFFF))
        self._lights.pop(int(light_id), None)

    @property
    def lights(self) -> Mapping[int, Light]:
        """The attached lights by light id (a copy): those attached from Python
        (:meth:`light` reaches the others, e.g. a loaded scene's)."""
        return dict(self._lights)

    def light(self, light_id: int) -> Light:
        """coray_scene_get_light(): the light attached with this id, also one the
        scene was loaded with (the file's lights from id 0, then a daylight's sun): the
        attached object for one attached from Python (while it is not released), else
        a :class:`Light` on a new handle; a change to its fields shows at the
        next :meth:`commit`. Raises InvalidArgument for an id not attached."""
        known = self._lights.get(int(light_id))
        if known is not None and not known.released:
            return known
        out = ffi.new("CorayLight *")
        check(lib.coray_scene_get_light(self._ptr, int(light_id) & 0xFFFFFFFF, out))
        return Light._adopt_raw(self.device, out[0])

    def commit(self) -> None:
        """coray_scene_commit(): take the attached instances' transforms, flags and
        committed geometries and build the top-level tree; for rendering, also copy the
        current parameters of the instances' materials (and their textures' wrap modes)
        and of the attached lights; later changes to them show at the next commit.

        Raises:
            InvalidOperation: an attached instance's geometry was never committed
                (the message names the instance and geometry ids), or queries are
                running on this scene.
            InvalidArgument: an instance's transform puts its geometry beyond
                MAX_COORDINATE or scales areas beyond float (the message names the
                instance).
            OutOfMemory. The previous state stays.
        """
        check(lib.coray_scene_commit(self._ptr))

    def set_environment(self, texture: Optional[Texture] = None, scale: float = 1.0,
                        rotation_degrees: float = 0.0, up: Any = (0.0, 1.0, 0.0),
                        samples: int = 16) -> None:
        """coray_scene_set_environment(): light the scene with an equirectangular HDR
        panorama and show it to rays that miss, from the next commit on; texture=None
        removes it (misses then see the background).

        The panorama's row 0 is the zenith, its column 0 looks down -Z (before the
        rotation); texel values times scale are the radiance in cd/m^2. up maps the
        zenith onto a world direction; rotation_degrees turns it about that axis
        (right-handed). samples: importance samples per shading point, 1..4096. The
        scene copies the texels now; later texture changes do not reach it.

        Raises InvalidArgument for a dead or foreign texture, a bad field (named), or
        negative or non-finite texels.
        """
        if texture is not None and not isinstance(texture, Texture):
            invalid_argument(f"texture = {texture!r} is not a coray.Texture or None")
        desc = ffi.new("CorayEnvironmentDesc *")
        lib.coray_environment_desc_init(desc)
        desc.scale = scalar(scale, "scale")
        desc.rotation_degrees = scalar(rotation_degrees, "rotation_degrees")
        desc.up = list(vector(up, "up", broadcast=False))
        desc.samples = uint32(samples, "samples")
        check(lib.coray_scene_set_environment(self._ptr, ffi.NULL if texture is None else texture.handle, desc))

    def set_sky(self, daylight: Any) -> None:
        """coray_scene_set_sky(): the clear sky of a :class:`coray.Daylight` as the
        scene's environment (replacing any), from the next commit on: it lights Phong
        and tabulated surfaces and is seen by rays that miss. The sun's disc is not in
        it (attach :meth:`coray.Light.sun`). At night (the sun's centre below the
        horizon) the scene gets no environment.

        Raises InvalidArgument for a bad daylight field (named, as
        :func:`coray.daylight_compute`) or a daylight that is not a coray.Daylight.
        """
        check(lib.coray_scene_set_sky(self._ptr, daylight_desc(daylight)))

    @property
    def info(self) -> SceneInfo:
        """coray_scene_get_info(): statistics of the committed state."""
        info = ffi.new("CoraySceneInfo *")
        info.struct_size = ffi.sizeof("CoraySceneInfo")
        check(lib.coray_scene_get_info(self._ptr, info))
        return SceneInfo(info.instance_count, info.triangle_count, tuple(info.bounds_lo),
                         tuple(info.bounds_hi), info.top_node_count, info.top_depth,
                         info.top_build_seconds, info.commit_count, bool(info.committed),
                         info.flags, enum_or_int(int(info.top_build_quality), BuildQuality))

    # -- single rays ----------------------------------------------------------------

    def intersect(self, ray: RayLike) -> Hit:
        """coray_intersect1(): the first hit along one ray (a :class:`coray.Ray`, a
        RAY_DTYPE record or ``(org, dir[, tnear, tfar])``); a miss is a falsy Hit.

        Raises InvalidOperation before the first commit; InvalidArgument for a
        dead scene or a malformed ray.
        """
        c_ray, c_hit, ray_bytes, hit_bytes = _scratch.intersect1
        pack_ray(ray_bytes, ray)
        status = lib.coray_intersect1(self._ptr, c_ray, c_hit)
        if status:
            check(status)
        return hit_from_bytes(hit_bytes)

    def occluded(self, ray: RayLike) -> bool:
        """coray_occluded1(): whether anything lies on the ray's segment."""
        scratch = _scratch
        pack_ray(scratch.ray_bytes, ray)
        check(lib.coray_occluded1(self._ptr, scratch.ray, scratch.flag))
        return bool(scratch.flag[0])

    def intersect_all(self, ray: RayLike, capacity: Optional[int] = 16) -> HitList:
        """coray_intersect_all1(): every hit up to and including the first opaque
        one, nearest first (hits on transparent geometry, then the opaque hit). A
        surface is reported once even on an edge shared by two of its triangles.

        At most capacity hits are returned (the nearest); ``total_count`` of the
        result is the number found. capacity=None returns them all (the query is
        repeated with a larger buffer when needed).
        """
        scratch = _scratch
        pack_ray(scratch.ray_bytes, ray)
        grow = capacity is None
        size = 16 if grow else int(capacity)
        if size < 0 or size > 0xFFFFFFFF:
            invalid_argument(f"capacity = {capacity} is outside 0..2^32-1")
        count = ffi.new("uint32_t *")
        while True:
            hits = ffi.new("CorayHit[]", size) if size else ffi.NULL
            check(lib.coray_intersect_all1(self._ptr, scratch.ray, hits, size, count))
            if not grow or count[0] <= size:
                break
            size = int(count[0])
        found = min(size, int(count[0]))
        data = ffi.buffer(hits) if found else b""
        result = HitList(hit_from_bytes(data, 36 * i) for i in range(found))
        result.total_count = int(count[0])
        return result

    # -- streams of rays ----------------------------------------------------------

    def intersect_rays(self, rays: np.ndarray, out: Optional[np.ndarray] = None) -> np.ndarray:
        """coray_intersect_stream(): first hits of an array of rays, without copies.

        rays is a C-contiguous array of dtype :data:`coray.RAY_DTYPE` (any shape);
        its buffer is passed to C as is (ffi.from_buffer). The result, an array of
        :data:`coray.HIT_DTYPE` of the same shape, is written by C directly; pass
        out to reuse one. Raises InvalidArgument for a wrong dtype, shape or a
        non-contiguous array, InvalidOperation before the first commit.
        """
        rays = as_ray_array(rays)
        if out is None:
            out = np.empty(rays.shape, dtype=HIT_DTYPE)
        else:
            self._check_out(out, rays.shape, HIT_DTYPE)
        count = rays.size
        if count == 0:
            check(lib.coray_intersect_stream(self._ptr, ffi.NULL, ffi.NULL, 0))
            return out
        check(lib.coray_intersect_stream(
            self._ptr, ffi.from_buffer("CorayRay[]", rays),
            ffi.from_buffer("CorayHit[]", out, require_writable=True), count))
        return out

    def occluded_rays(self, rays: np.ndarray, out: Optional[np.ndarray] = None) -> np.ndarray:
        """coray_occluded_stream(): a bool array, True where the ray's segment is
        blocked. rays as for :meth:`intersect_rays`; out, if given, a C-contiguous
        bool array of the same shape."""
        rays = as_ray_array(rays)
        if out is None:
            out = np.empty(rays.shape, dtype=np.bool_)
        else:
            self._check_out(out, rays.shape, np.bool_)
        count = rays.size
        if count == 0:
            check(lib.coray_occluded_stream(self._ptr, ffi.NULL, ffi.NULL, 0))
            return out
        check(lib.coray_occluded_stream(
            self._ptr, ffi.from_buffer("CorayRay[]", rays),
            ffi.from_buffer("uint8_t[]", out, require_writable=True), count))
        return out

    def intersect_arrays(self, origins: Any, directions: Any, tnear: Any = 0.0,
                         tfar: Any = math.inf) -> np.ndarray:
        """First hits of rays given as origins (N, 3) and directions (N, 3) arrays
        (tnear/tfar scalars or (N,)); builds a RAY_DTYPE array (one copy) and calls
        :meth:`intersect_rays`."""
        return self.intersect_rays(make_rays(origins, directions, tnear, tfar))

    def occluded_arrays(self, origins: Any, directions: Any, tnear: Any = 0.0,
                        tfar: Any = math.inf) -> np.ndarray:
        """As :meth:`intersect_arrays`, for :meth:`occluded_rays`."""
        return self.occluded_rays(make_rays(origins, directions, tnear, tfar))

    @staticmethod
    def _check_out(out: Any, shape: tuple[int, ...], dtype: Any) -> None:
        if not isinstance(out, np.ndarray) or out.dtype != np.dtype(dtype):
            invalid_argument(f"out must be a NumPy array of dtype {np.dtype(dtype)}")
        if out.shape != shape:
            invalid_argument(f"out.shape = {out.shape} is not the rays' shape {shape}")
        if not out.flags.c_contiguous or not out.flags.writeable:
            invalid_argument("out must be C-contiguous and writeable")

    # -- illuminance ----------------------------------------------------------------

    def illuminance(self, points: Any, normals: Any, seed: int = 0, first_index: int = 0) -> np.ndarray:
        """coray_illuminance(): the illuminance in lux at sensor points, each facing its
        normal, from the scene's lights (and environment) with the shadows and
        transparent attenuation of a render: E = sum of I cos(theta) / r^2 over the
        visible lights.

        points and normals are (N, 3) arrays (a normal need not be unit length);
        C-contiguous float32 arrays are passed to C as they are, others are converted
        once. seed drives area-light and environment sampling (sensor i uses
        (seed, first_index + i)), so a sensor's result depends neither on the thread
        count nor on the other sensors: a chunk of a larger set, given the index of its
        first sensor in the set as first_index, gives the whole set's lux bit for bit.
        Returns a float32 array of N lux values.

        Raises:
            InvalidArgument: a wrong shape or type, shapes that differ, a non-finite
                coordinate or a zero normal (named by index: "normal 12 is (0, 0, 0)").
            InvalidOperation: the scene was never committed, or a commit is running.
        """
        p = _sensor_array(points, "points")
        n = _sensor_array(normals, "normals")
        if p.shape != n.shape:
            invalid_argument(f"points has shape {p.shape} but normals has shape {n.shape}: "
                             "one normal per point")
        settings = ffi.new("CorayIlluminanceSettings *")
        settings.struct_size = ffi.sizeof("CorayIlluminanceSettings")
        settings.seed = uint32(seed, "seed")
        if isinstance(first_index, bool) or not isinstance(first_index, (int, np.integer)) \
                or not 0 <= int(first_index) < 2 ** 64:
            invalid_argument(f"first_index = {first_index!r} is not an integer in [0, 2^64)")
        settings.first_index = int(first_index)
        count = p.shape[0]
        out = np.empty(count, dtype=np.float32)
        if count == 0:
            check(lib.coray_illuminance(self._ptr, ffi.NULL, ffi.NULL, 0, ffi.NULL, settings))
            return out
        check(lib.coray_illuminance(
            self._ptr, ffi.from_buffer("float[]", p), ffi.from_buffer("float[]", n), count,
            ffi.from_buffer("float[]", out, require_writable=True), settings))
        return out

    # -- packets ------------------------------------------------------------------

    @staticmethod
    def _packet_rays(width: int, rays: Any, valid: Any) -> tuple[Any, Any, Any]:
        if width not in PACKET_WIDTHS:
            invalid_argument(f"packet width = {width} is not 4, 8 or 16")
        ray_array = rays_from(rays)
        if ray_array.shape != (width,):
            invalid_argument(f"rays has shape {ray_array.shape}, a packet of {width} needs ({width},)")
        if valid is None:
            mask = np.ones(width, dtype=np.int32)
        else:
            mask = np.asarray(valid)
            if mask.shape != (width,):
                invalid_argument(f"valid has shape {mask.shape}, expected ({width},)")
            mask = (mask != 0).astype(np.int32)
        c_type = f"CorayRay{width}"
        packet, owner = aligned_new(c_type, ffi.alignof(c_type))
        soa = np.frombuffer(ffi.buffer(packet), dtype=np.float32).reshape(8, width)
        for row, name in enumerate(RAY_DTYPE.names):
            soa[row] = ray_array[name]
        c_valid = ffi.new("int32_t[]", mask.tolist())
        return (packet, owner), c_valid, mask

    def intersect_packet(self, rays: Any, valid: Any = None, *,
                         out: Optional[np.ndarray] = None) -> np.ndarray:
        """coray_intersect4/8/16(): first hits of a packet of 4, 8 or 16 rays.

        rays: a RAY_DTYPE array (or sequence of rays) of the packet's width; valid:
        one bool per lane (default all). The rays are copied into a CorayRayN SoA
        struct aligned to 16/32/64 bytes. Returns a HIT_DTYPE array of the width;
        inactive lanes are not written by C: they keep out's contents (default:
        miss records).
        """
        width = len(rays)
        (packet, _owner), c_valid, _ = self._packet_rays(width, rays, valid)
        c_type = f"CorayHit{width}"
        hits, _hits_owner = aligned_new(c_type, ffi.alignof(c_type))
        if out is None:
            out = np.repeat(MISS_RECORD, width)
        else:
            self._check_out(out, (width,), HIT_DTYPE)
        floats = np.frombuffer(ffi.buffer(hits), dtype=np.float32).reshape(9, width)
        ids = floats.view(np.uint32)
        for row, name in enumerate(HIT_DTYPE.names):
            (floats if row < 6 else ids)[row] = out[name]
        function = {4: lib.coray_intersect4, 8: lib.coray_intersect8, 16: lib.coray_intersect16}[width]
        check(function(c_valid, self._ptr, packet, hits))
        for row, name in enumerate(HIT_DTYPE.names):
            out[name] = (floats if row < 6 else ids)[row]
        return out

    def occluded_packet(self, rays: Any, valid: Any = None, *,
                        out: Optional[np.ndarray] = None) -> np.ndarray:
        """coray_occluded4/8/16(): one int32 per lane, 1 if blocked, 0 if not.
        Inactive lanes are not written: they keep out's values (default 0). out, if
        given, is an int32 array of the packet's width, updated in place."""
        width = len(rays)
        (packet, _owner), c_valid, _ = self._packet_rays(width, rays, valid)
        if out is None:
            out = np.zeros(width, dtype=np.int32)
        else:
            self._check_out(out, (width,), np.int32)
        occluded = ffi.new("int32_t[]", out.tolist())
        function = {4: lib.coray_occluded4, 8: lib.coray_occluded8, 16: lib.coray_occluded16}[width]
        check(function(c_valid, self._ptr, packet, occluded))
        out[:] = list(occluded)
        return out


    # -- arrays of 16-ray packets -------------------------------------------------

    @staticmethod
    def _packet_array_rays(rays: Any, valid: Any) -> tuple[int, Any, Any, np.ndarray]:
        """Checks rays (16 * count) and valid (one per ray) and copies the rays into
        one 64-byte aligned ``CorayRay16[count]``: (count, (packets, owner), mask)."""
        ray_array = rays_from(rays)
        if ray_array.ndim != 1 or ray_array.size % 16:
            invalid_argument(f"rays has shape {ray_array.shape}, packets of 16 need (16 * count,)")
        count = ray_array.size // 16
        if valid is None:
            mask = np.ones(ray_array.size, dtype=np.int32)
        else:
            mask = np.asarray(valid)
            if mask.shape != ray_array.shape:
                invalid_argument(f"valid has shape {mask.shape}, expected {ray_array.shape} "
                                 "(one per ray)")
            mask = np.ascontiguousarray(mask != 0, dtype=np.int32)
        if count == 0:
            return 0, (ffi.NULL, None), mask
        packets, owner = aligned_new("CorayRay16", ffi.alignof("CorayRay16"), count=count)
        # AoS (count, 16 lanes, 8 fields) -> SoA (count, 8 fields, 16 lanes)
        soa = np.frombuffer(ffi.buffer(packets, count * ffi.sizeof("CorayRay16")),
                            dtype=np.float32).reshape(count, 8, 16)
        aos = np.ascontiguousarray(ray_array).view(np.float32).reshape(count, 16, 8)
        soa[...] = aos.transpose(0, 2, 1)
        return count, (packets, owner), mask

    def intersect_packets(self, rays: Any, valid: Any = None, *,
                          out: Optional[np.ndarray] = None) -> np.ndarray:
        """coray_intersect_packets16(): first hits of an array of 16-ray packets, the
        large coherent packets: each run of four consecutive packets whose active
        lanes share one origin and one direction octant (an 8x8 pixel tile as four
        4x4 packets) is traced as one frustum. Results equal :meth:`intersect_packet`
        on each packet, lane by lane.

        rays: a RAY_DTYPE array (or sequence of rays) of 16 * count rays, packet p
        being ``rays[16 p:16 p + 16]``; valid: one bool per ray (default all). The rays
        are copied into one 64-byte aligned ``CorayRay16[count]`` (a vectorised
        transpose, no per-ray Python work). Returns a HIT_DTYPE array of 16 * count
        hits; inactive lanes are not written by C: they keep out's contents (default:
        miss records). out, if given, is a C-contiguous HIT_DTYPE array of that shape,
        updated in place.

        Raises InvalidArgument (a ValueError) for a ray count that is not a multiple
        of 16 or a valid/out of another shape, InvalidOperation before the first
        commit.
        """
        count, (packets, _owner), mask = self._packet_array_rays(rays, valid)
        if out is None:
            out = np.repeat(MISS_RECORD, 16 * count)
        else:
            self._check_out(out, (16 * count,), HIT_DTYPE)
        if count == 0:
            check(lib.coray_intersect_packets16(ffi.NULL, self._ptr, ffi.NULL, ffi.NULL, 0))
            return out
        hits, _hits_owner = aligned_new("CorayHit16", ffi.alignof("CorayHit16"), count=count)
        # HIT_DTYPE is nine 4-byte fields: moved as uint32 bits, (count, 16, 9) <-> (count, 9, 16)
        soa = np.frombuffer(ffi.buffer(hits, count * ffi.sizeof("CorayHit16")),
                            dtype=np.uint32).reshape(count, 9, 16)
        aos = out.view(np.uint32).reshape(count, 16, 9)
        soa[...] = aos.transpose(0, 2, 1)
        check(lib.coray_intersect_packets16(ffi.from_buffer("int32_t[]", mask), self._ptr, packets,
                                            hits, count))
        aos[...] = soa.transpose(0, 2, 1)
        return out

    def occluded_packets(self, rays: Any, valid: Any = None, *,
                         out: Optional[np.ndarray] = None) -> np.ndarray:
        """coray_occluded_packets16(): occlusion of an array of 16-ray packets, traced
        as in :meth:`intersect_packets`: one int32 per ray, 1 if blocked, 0 if not.
        Inactive lanes are not written: they keep out's values (default 0). out, if
        given, is a C-contiguous int32 array of 16 * count, written by C directly."""
        count, (packets, _owner), mask = self._packet_array_rays(rays, valid)
        if out is None:
            out = np.zeros(16 * count, dtype=np.int32)
        else:
            self._check_out(out, (16 * count,), np.int32)
        if count == 0:
            check(lib.coray_occluded_packets16(ffi.NULL, self._ptr, ffi.NULL, ffi.NULL, 0))
            return out
        check(lib.coray_occluded_packets16(ffi.from_buffer("int32_t[]", mask), self._ptr, packets,
                                           ffi.from_buffer("int32_t[]", out, require_writable=True),
                                           count))
        return out

def iter_packets(rays: np.ndarray, width: int) -> Iterable[tuple[np.ndarray, np.ndarray]]:
    """Split a RAY_DTYPE array into packets of width rays and their valid masks
    (the last packet padded with inactive lanes)."""
    rays = as_ray_array(rays).reshape(-1)
    for start in range(0, rays.size, width):
        chunk = rays[start:start + width]
        valid = np.zeros(width, dtype=bool)
        valid[:chunk.size] = True
        if chunk.size < width:
            padded = np.zeros(width, dtype=RAY_DTYPE)
            padded[:chunk.size] = chunk
            chunk = padded
        yield chunk, valid
