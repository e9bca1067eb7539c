"""Rays and hits: NumPy dtypes matching CorayRay/CorayHit, and small value types."""
from __future__ import annotations

import math
import struct
from typing import Any, Iterable, NamedTuple, Sequence, Union

import numpy as np

from coray._ffi import ffi, lib
from coray.errors import invalid_argument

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
    """One ray: the segment org + t * dir for t in [tnear, tfar] (dir need not be
    normalized). A ray with a NaN or a zero direction misses."""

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
