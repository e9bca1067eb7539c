"""Rays and hits: NumPy dtypes matching CorayRay/CorayHit, small value types, and the
origins of rays that leave hits (offset_ray_origins)."""
from __future__ import annotations

import math
import struct
from typing import Any, Iterable, NamedTuple, Sequence, Union

import numpy as np

from coray._ffi import ffi, lib
from coray.errors import check, invalid_argument

#: Id reported in hits where there is none (a miss): CORAY_INVALID_ID.
INVALID_ID: int = int(lib.CORAY_INVALID_ID)

_RAY_FIELDS = ("org_x", "org_y", "org_z", "tnear", "dir_x", "dir_y", "dir_z", "tfar")
_HIT_FLOAT_FIELDS = ("t", "u", "v", "Ng_x", "Ng_y", "Ng_z")
_HIT_ID_FIELDS = ("geometry_id", "primitive_id", "instance_id")

#: Structured dtype with exactly the layout of ``CorayRay`` (32 bytes, float32 fields).
RAY_DTYPE = np.dtype([(name, np.float32) for name in _RAY_FIELDS])

#: Structured dtype with exactly the layout of ``CorayHit`` (36 bytes).
HIT_DTYPE = np.dtype([(name, np.float32) for name in _HIT_FLOAT_FIELDS]
                     + [(name, np.uint32) for name in _HIT_ID_FIELDS])


def _verify_layout(dtype: np.dtype, c_type: str) -> None:
    if dtype.itemsize != ffi.sizeof(c_type):
        raise ImportError(f"coray: {c_type} is {ffi.sizeof(c_type)} bytes but its NumPy dtype "
                          f"{dtype.itemsize}; the binding does not match coray.h")
    for name in dtype.names:
        if dtype.fields[name][1] != ffi.offsetof(c_type, name):
            raise ImportError(f"coray: {c_type}.{name} is at byte {ffi.offsetof(c_type, name)}, "
                              f"the NumPy dtype has it at {dtype.fields[name][1]}")


_verify_layout(RAY_DTYPE, "CorayRay")
_verify_layout(HIT_DTYPE, "CorayHit")

#: A miss as CorayHit documents it: t = inf, u = v = 0, Ng = 0, every id INVALID_ID.
MISS_RECORD = np.array((math.inf, 0, 0, 0, 0, 0, INVALID_ID, INVALID_ID, INVALID_ID),
                       dtype=HIT_DTYPE)

Vector3 = Sequence[float]


class Ray(NamedTuple):
    """One ray: the segment org + t * dir for t in [tnear, tfar], 0 <= tnear <= tfar
    (dir need not be normalized). An invalid ray misses in every query, never an
    error: a NaN, a non-finite origin or direction, a zero direction, tnear > tfar or
    a negative tnear (not clamped to 0; -0 counts as 0). A ray leaving a surface
    starts at :func:`offset_ray_origins` of its hit, with tnear = 0."""

    org: Vector3
    dir: Vector3
    tnear: float = 0.0
    tfar: float = math.inf


class Hit(NamedTuple):
    """One hit (CorayHit). On a miss t = inf and every id is INVALID_ID; a Hit is
    truthy exactly when something was hit.

    u, v are barycentrics: point = (1-u-v) p0 + u p1 + v p2. Ng is the geometric
    normal in world space, (p1 - p0) x (p2 - p0), not normalized.
    """

    t: float
    u: float
    v: float
    Ng: tuple[float, float, float]
    geometry_id: int
    primitive_id: int
    instance_id: int

    @property
    def is_hit(self) -> bool:
        """Whether the ray hit anything (geometry_id is not INVALID_ID)."""
        return self[4] != INVALID_ID

    @property
    def miss(self) -> bool:
        """Whether the ray missed."""
        return self[4] == INVALID_ID

    def __bool__(self) -> bool:
        return self[4] != INVALID_ID

    @classmethod
    def from_c(cls, hit: Any) -> "Hit":
        """Copy a ``CorayHit`` cdata (a struct or a pointer to one) into a Hit."""
        if ffi.typeof(hit).kind == "struct":
            hit = ffi.addressof(hit)
        return hit_from_bytes(ffi.buffer(hit, _HIT_STRUCT.size))

    @classmethod
    def from_record(cls, record: Any) -> "Hit":
        """Copy one element of a HIT_DTYPE array (or its bytes) into a Hit."""
        return hit_from_bytes(record.tobytes() if hasattr(record, "tobytes") else record)


_RAY_STRUCT = struct.Struct("=8f")
_HIT_STRUCT = struct.Struct("=6f3I")
assert _RAY_STRUCT.size == RAY_DTYPE.itemsize and _HIT_STRUCT.size == HIT_DTYPE.itemsize
_new_hit = tuple.__new__


def hit_from_bytes(data: Any, offset: int = 0) -> Hit:
    """A Hit from the 36 bytes of one CorayHit at offset in data (bytes, a buffer or
    ffi.buffer)."""
    t, u, v, nx, ny, nz, geometry_id, primitive_id, instance_id = _HIT_STRUCT.unpack_from(data, offset)
    return _new_hit(Hit, (t, u, v, (nx, ny, nz), geometry_id, primitive_id, instance_id))


RayLike = Union[Ray, Sequence[Any], np.void]


def pack_ray(buffer: Any, ray: RayLike) -> None:
    """Write a Ray, a RAY_DTYPE record or a sequence ``(org, dir[, tnear[, tfar]])``
    into the 32 bytes of a CorayRay (a writable buffer, e.g. ffi.buffer)."""
    try:
        if type(ray) is Ray:
            (ox, oy, oz), (dx, dy, dz), tnear, tfar = ray
        elif isinstance(ray, np.void):
            if ray.dtype != RAY_DTYPE:
                invalid_argument(f"ray.dtype = {ray.dtype} is not coray.RAY_DTYPE")
            buffer[:] = ray.tobytes()
            return
        else:
            org, direction, *rest = ray
            if len(rest) > 2:
                invalid_argument(f"ray = {ray!r} has more than 4 parts")
            (ox, oy, oz), (dx, dy, dz) = org, direction
            tnear = rest[0] if len(rest) > 0 else 0.0
            tfar = rest[1] if len(rest) > 1 else math.inf
        _RAY_STRUCT.pack_into(buffer, 0, ox, oy, oz, tnear, dx, dy, dz, tfar)
    except (TypeError, ValueError, struct.error) as error:
        invalid_argument(f"ray = {ray!r} is not a coray.Ray or (org, dir[, tnear, tfar]) with "
                         f"3-vectors and numbers ({error})")


def fill_c_ray(c_ray: Any, ray: RayLike) -> None:
    """Write a ray (as :func:`pack_ray` takes it) into a ``CorayRay`` cdata."""
    pack_ray(ffi.buffer(c_ray, _RAY_STRUCT.size), ray)


def as_ray_array(rays: Any, name: str = "rays") -> np.ndarray:
    """Check that rays is a C-contiguous RAY_DTYPE array (no copy is made)."""
    if not isinstance(rays, np.ndarray):
        invalid_argument(f"{name} must be a NumPy array of coray.RAY_DTYPE, not {type(rays).__name__}"
                         " (coray.make_rays builds one)")
    if rays.dtype != RAY_DTYPE:
        invalid_argument(f"{name}.dtype = {rays.dtype} is not coray.RAY_DTYPE")
    if not rays.flags.c_contiguous:
        invalid_argument(f"{name} is not C-contiguous (use np.ascontiguousarray)")
    return rays


def make_rays(origins: Any, directions: Any, tnear: Any = 0.0, tfar: Any = math.inf) -> np.ndarray:
    """Build a RAY_DTYPE array from origins (N,3), directions (N,3) and scalar or (N,)
    tnear/tfar. Either of origins/directions may be a single (3,) vector, broadcast."""
    org = np.asarray(origins, dtype=np.float32)
    direction = np.asarray(directions, dtype=np.float32)
    if org.shape[-1:] != (3,) or direction.shape[-1:] != (3,):
        invalid_argument(f"origins {org.shape} and directions {direction.shape} must have a "
                         "last axis of length 3")
    try:
        shape = np.broadcast_shapes(org.shape[:-1], direction.shape[:-1], np.shape(tnear),
                                    np.shape(tfar))
    except ValueError:
        invalid_argument(f"origins {org.shape}, directions {direction.shape}, tnear "
                         f"{np.shape(tnear)} and tfar {np.shape(tfar)} do not broadcast")
    rays = np.empty(shape, dtype=RAY_DTYPE)
    for axis, suffix in enumerate("xyz"):
        rays["org_" + suffix] = org[..., axis]
        rays["dir_" + suffix] = direction[..., axis]
    rays["tnear"] = tnear
    rays["tfar"] = tfar
    return rays


def rays_from(rays: Iterable[RayLike]) -> np.ndarray:
    """A RAY_DTYPE array from an array of that dtype (returned as is) or from an
    iterable of Ray / (org, dir[, tnear, tfar])."""
    if isinstance(rays, np.ndarray) and rays.dtype == RAY_DTYPE:
        return rays
    items = list(rays)
    out = np.empty(len(items), dtype=RAY_DTYPE)
    raw = out.view(np.uint8).reshape(len(items), RAY_DTYPE.itemsize)
    for i, ray in enumerate(items):
        pack_ray(memoryview(raw[i]), ray)
    return out


def _vectors(value: Any, name: str) -> np.ndarray:
    try:
        array = np.asarray(value, dtype=np.float32)
    except (TypeError, ValueError):
        invalid_argument(f"{name} is not a (3,) or (N, 3) array of numbers")
    if array.ndim not in (1, 2) or array.shape[-1] != 3:
        invalid_argument(f"{name} has shape {array.shape}, expected (3,) or (N, 3)")
    return array


def offset_ray_origins(points: Any, normals: Any, directions: Any) -> np.ndarray:
    """coray_offset_ray_origins(): origins for rays that leave surfaces, each hit
    point moved off its triangle just far enough that the new ray does not hit the
    surface it leaves, at any distance from the world origin (Waechter and Binder
    2019, Ray Tracing Gems ch. 6; the renderer's shadow, reflection and refraction
    rays use the same code). Start the new rays there with tnear = 0.

    points: the hit points, best the barycentric point (1-u-v) p0 + u p1 + v p2 of
    the hit triangle (org + t * dir works while t * |dir| is not much larger than the
    point's distance from the origin). normals: the hits' geometric normals
    (:attr:`Hit.Ng`, any length, either orientation; not shading normals).
    directions: the new rays' directions; each point moves to the side its ray
    leaves toward (along Ng where dot(Ng, dir) >= 0, else along -Ng). Each is a (3,)
    vector or an (N, 3) array; a (3,) one is used for every row. Returns float32
    origins of the broadcast shape, (3,) or (N, 3).

    Each coordinate moves by at most 256 float steps (2^-15 of its magnitude), or
    2^-16 within 1/32 of 0: |origin - point| <= (2^-16 + 2^-15 max|p_i|)(1 + 2^-13).
    A pure function, safe from any thread; the same bits as from C and Rust.

    Raises:
        InvalidArgument: a wrong shape or type, shapes that do not broadcast, a
            non-finite value, a zero normal or direction, or a coordinate within 256
            ulps of FLT_MAX, named by array and row ("normals[3] = (0, 0, 0) is zero").

    >>> import coray
    >>> coray.offset_ray_origins([1, 2, -3], [0, 0, 5], [0, 0, 1]).tolist()
    [1.0, 2.0, -2.99993896484375]
    """
    arrays = [_vectors(points, "points"), _vectors(normals, "normals"), _vectors(directions, "directions")]
    try:
        shape = np.broadcast_shapes(*(a.shape for a in arrays))
    except ValueError:
        invalid_argument(f"points {arrays[0].shape}, normals {arrays[1].shape} and directions "
                         f"{arrays[2].shape} do not broadcast")
    p, n, d = (np.ascontiguousarray(np.broadcast_to(a, shape).reshape(-1, 3)) for a in arrays)
    count = p.shape[0]
    out = np.empty((count, 3), dtype=np.float32)
    if count == 0:
        check(lib.coray_offset_ray_origins(ffi.NULL, ffi.NULL, ffi.NULL, 0, ffi.NULL))
    else:
        check(lib.coray_offset_ray_origins(
            ffi.from_buffer("float[]", p), ffi.from_buffer("float[]", n), ffi.from_buffer("float[]", d), count,
            ffi.from_buffer("float[]", out, require_writable=True)))
    return out.reshape(shape)
