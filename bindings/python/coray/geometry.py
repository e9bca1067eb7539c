"""Geometry: a triangle mesh with its own kd-tree."""
from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

from coray._ffi import ffi, lib
from coray._handle import Handle
from coray._values import enum_member, enum_or_int
from coray.device import Device
from coray.errors import check, invalid_argument
from coray.material import Material

OPAQUE: int = lib.CORAY_GEOMETRY_OPAQUE
TRANSPARENT: int = lib.CORAY_GEOMETRY_TRANSPARENT


class BuildQuality(enum.IntEnum):
    """CorayBuildQuality: how much work a kd-tree build does for the speed of the rays
    that later traverse it — a geometry's own tree (:attr:`Geometry.build_quality`)
    or a scene's top-level tree over its instances (:attr:`coray.Scene.build_quality`).
    Every level gives the same query results (only where a ray meets an edge shared by
    triangles at the same t may another of them be reported); only build time, trace
    speed and the tree's memory differ. coray.h (CorayBuildQuality) says more.
    """

    #: Binned SAH, straddling triangles not clipped: the cheapest build, slower rays.
    #: For geometry rebuilt often and top levels whose instances move.
    LOW = lib.CORAY_BUILD_QUALITY_LOW
    #: Binned SAH with perfect splits (straddling triangles clipped to each child
    #: cell), the default: a dearer build than LOW's, faster rays.
    MEDIUM = lib.CORAY_BUILD_QUALITY_MEDIUM
    #: The exact O(N log N) SAH sweep with perfect splits at every node: the slowest
    #: build, the fastest rays. For static geometry traced many times.
    HIGH = lib.CORAY_BUILD_QUALITY_HIGH


def build_quality_value(quality: Any) -> int:
    """The C value of a build quality given as a :class:`BuildQuality`, its name
    ("low", "medium", "high", any case) or an int (passed through as the 32 bits C
    gets: the library rejects a value it does not know, naming it)."""
    return enum_member(quality, BuildQuality, "build_quality") & 0xFFFFFFFF


@dataclass(frozen=True)
class GeometryInfo:
    """CorayGeometryInfo: statistics of a geometry's last successful commit."""

    geometry_id: int
    triangle_count: int
    degenerate_count: int
    vertex_count: int
    node_count: int
    leaf_count: int
    tree_depth: int
    byte_size: int
    build_seconds: float
    build_count: int
    committed: bool
    flags: int
    #: The level the committed tree was built with (LOW before the first commit).
    build_quality: BuildQuality | int


def _buffer_for(array: Any, name: str, dtype: type, copy: bool,
                columns: int = 3) -> tuple[np.ndarray, int]:
    """The (N, columns) array to hand to C and its row stride in bytes.

    Rows may be strided (e.g. the first three columns of an (N, 4) array) as long as
    each row's elements are packed and the stride is a multiple of 4 bytes; the
    C API takes the stride. Anything else is converted when copy is True, rejected
    otherwise.
    """
    if copy:
        if not isinstance(array, np.ndarray):
            try:
                array = np.asarray(array)
            except (TypeError, ValueError) as error:
                invalid_argument(f"{name} is not an (N, {columns}) array ({error})")
        if array.size == 0 and array.ndim == 1:
            array = array.astype(dtype).reshape(0, columns)  # [] -> an empty buffer
    elif not isinstance(array, np.ndarray):
        invalid_argument(f"{name} must be a NumPy array with copy=False, not {type(array).__name__}")
    if array.ndim != 2 or array.shape[1] != columns:
        invalid_argument(f"{name}.shape = {array.shape} is not (N, {columns})")
    if array.dtype != dtype:
        if not copy:
            invalid_argument(f"{name}.dtype = {array.dtype} is not {np.dtype(dtype)} "
                             "(copy=False shares the buffer, so it cannot convert)")
        if dtype is np.uint32:
            if array.dtype.kind not in "iub":
                invalid_argument(f"{name}.dtype = {array.dtype} is not an integer type")
            if array.size and (array.min() < 0 or array.max() > 0xFFFFFFFF):
                bad = int(np.argmax((array < 0) | (array > 0xFFFFFFFF)))
                invalid_argument(f"{name} entry {bad // 3} = {array.reshape(-1)[bad]} is "
                                 "outside uint32")
        elif array.dtype.kind not in "fiub":
            invalid_argument(f"{name}.dtype = {array.dtype} is not a number type")
        array = array.astype(dtype)
    item = array.itemsize
    row, column = array.strides
    packed_rows = array.shape[0] <= 1 or (row >= columns * item and row % 4 == 0)
    if array.shape[0] and (column != item or not packed_rows):
        if not copy:
            invalid_argument(f"{name}.strides = {array.strides}: rows must hold {columns} "
                             f"packed {np.dtype(dtype)} and start every multiple of 4 bytes")
        array = np.ascontiguousarray(array)
        row = array.strides[0]
    stride = columns * item if array.shape[0] <= 1 else row
    return array, stride


def _data_pointer(array: np.ndarray, c_type: str) -> Any:
    if array.shape[0] == 0:
        return ffi.NULL
    return ffi.cast(c_type, array.__array_interface__["data"][0])


class Geometry(Handle):
    """A triangle mesh (``coray_geometry_create``) with its own kd-tree, owned by a
    device. Set vertices and indices, then :meth:`commit` to validate and build.

    Args:
        device: the owning device.
        build_quality: the kd-tree's :class:`BuildQuality` (default MEDIUM), as for
            :attr:`build_quality`.

    Raises InvalidArgument for a released or foreign device, or a bad build quality.
    """

    _C_TYPE = "CorayGeometry"

    def __init__(self, device: Device, *, build_quality: Optional[BuildQuality | str | int] = None) -> None:
        super().__init__()
        if not isinstance(device, Device):
            invalid_argument(f"device = {device!r} is not a coray.Device")
        out = ffi.new("CorayGeometry *")
        check(lib.coray_geometry_create(device.handle, out))
        self._adopt(out[0])
        self.device: Device = device
        self._flags: int = OPAQUE
        # Buffers shared with C (CORAY_BUFFER_SHARED): kept alive here until replaced.
        self._shared_vertices: Optional[np.ndarray] = None
        self._shared_indices: Optional[np.ndarray] = None
        self._shared_normals: Optional[np.ndarray] = None
        self._shared_texcoords: Optional[np.ndarray] = None
        self._material: Optional[Material] = None
        if build_quality is not None:
            self.build_quality = build_quality

    def set_vertices(self, vertices: Any, *, copy: bool = True) -> None:
        """coray_geometry_set_vertices(): vertex positions as an (N, 3) float32 array.

        With copy=True (CORAY_BUFFER_COPY) anything array-like of shape (N, 3) is
        converted and copied during the call. With copy=False (CORAY_BUFFER_SHARED)
        the array must already be float32 with packed rows; the geometry keeps a
        reference to it and reads it at every commit (change it, then commit again).
        Values are validated at commit (NaN/Inf raise InvalidArgument there).

        Raises:
            InvalidArgument: wrong shape or dtype, dead handle, more than 2^30 vertices.
            OutOfMemory.
        """
        array, stride = _buffer_for(vertices, "vertices", np.float32, copy)
        mode = lib.CORAY_BUFFER_COPY if copy else lib.CORAY_BUFFER_SHARED
        check(lib.coray_geometry_set_vertices(self._ptr, _data_pointer(array, "const float *"),
                                              array.shape[0], stride, mode))
        self._shared_vertices = None if copy else array

    def set_indices(self, indices: Any, *, copy: bool = True) -> None:
        """coray_geometry_set_indices(): triangles as an (M, 3) uint32 array of vertex
        indices. copy has the meaning of :meth:`set_vertices`; with copy=True other
        integer types are converted (values outside uint32 raise InvalidArgument).
        Indices are checked against the vertex count at commit.

        Raises:
            InvalidArgument: wrong shape or dtype, dead handle. OutOfMemory.
        """
        array, stride = _buffer_for(indices, "indices", np.uint32, copy)
        mode = lib.CORAY_BUFFER_COPY if copy else lib.CORAY_BUFFER_SHARED
        check(lib.coray_geometry_set_indices(self._ptr, _data_pointer(array, "const uint32_t *"),
                                             array.shape[0], stride, mode))
        self._shared_indices = None if copy else array

    def set_normals(self, normals: Any, *, copy: bool = True) -> None:
        """coray_geometry_set_normals(): per-vertex shading normals as an (N, 3) float32
        array (need not be unit length; the renderer normalizes the interpolated
        normal). None (or an empty array) removes them: the geometric normal is used.
        copy as for :meth:`set_vertices`. At commit the count must equal the vertex
        count and every value be finite. Used by rendering only.

        Raises InvalidArgument for a wrong shape or dtype, a dead handle.
        """
        if normals is None:
            check(lib.coray_geometry_set_normals(self._ptr, ffi.NULL, 0, 0, lib.CORAY_BUFFER_COPY))
            self._shared_normals = None
            return
        array, stride = _buffer_for(normals, "normals", np.float32, copy)
        mode = lib.CORAY_BUFFER_COPY if copy else lib.CORAY_BUFFER_SHARED
        check(lib.coray_geometry_set_normals(self._ptr, _data_pointer(array, "const float *"),
                                             array.shape[0], stride, mode))
        self._shared_normals = None if copy or array.shape[0] == 0 else array

    def set_texcoords(self, texcoords: Any, *, copy: bool = True) -> None:
        """coray_geometry_set_texcoords(): per-vertex texture coordinates as an (N, 2)
        float32 array of (u, v); v = 0 is the texture image's top row. None (or an
        empty array) removes them (every hit then has uv = its barycentrics). Checked
        at commit as the normals are; copy as for :meth:`set_vertices`.

        Raises InvalidArgument for a wrong shape or dtype, a dead handle.
        """
        if texcoords is None:
            check(lib.coray_geometry_set_texcoords(self._ptr, ffi.NULL, 0, 0, lib.CORAY_BUFFER_COPY))
            self._shared_texcoords = None
            return
        array, stride = _buffer_for(texcoords, "texcoords", np.float32, copy, columns=2)
        mode = lib.CORAY_BUFFER_COPY if copy else lib.CORAY_BUFFER_SHARED
        check(lib.coray_geometry_set_texcoords(self._ptr, _data_pointer(array, "const float *"),
                                               array.shape[0], stride, mode))
        self._shared_texcoords = None if copy or array.shape[0] == 0 else array

    @property
    def material(self) -> Optional[Material]:
        """The material of every triangle (None: the default diffuse grey 0.8);
        setting calls coray_geometry_set_material(). The geometry keeps it; an
        instance's own material overrides it. Takes effect at the next commit of the
        scenes using the geometry. Raises InvalidArgument for a dead material or one
        of another device."""
        return self._material

    @material.setter
    def material(self, material: Optional[Material]) -> None:
        if material is not None and not isinstance(material, Material):
            invalid_argument(f"material = {material!r} is not a coray.Material or None")
        check(lib.coray_geometry_set_material(self._ptr, material.handle if material is not None else ffi.NULL))
        self._material = material

    @property
    def shared_buffers(self) -> tuple[Optional[np.ndarray], Optional[np.ndarray]]:
        """The (vertices, indices) arrays shared with C (copy=False), or None each."""
        return self._shared_vertices, self._shared_indices

    @property
    def flags(self) -> int:
        """The pending CorayGeometryFlags (:data:`OPAQUE` or :data:`TRANSPARENT`);
        setting calls coray_geometry_set_flags() (InvalidArgument for unknown bits).
        Takes effect at the next commit of each scene using the geometry."""
        return self._flags

    @flags.setter
    def flags(self, flags: int) -> None:
        check(lib.coray_geometry_set_flags(self._ptr, int(flags) & 0xFFFFFFFF))
        self._flags = int(flags)

    @property
    def transparent(self) -> bool:
        """Whether the geometry is transparent: reported and passed through by
        :meth:`coray.Scene.intersect_all`."""
        return bool(self._flags & TRANSPARENT)

    @transparent.setter
    def transparent(self, value: bool) -> None:
        self.flags = (self._flags | TRANSPARENT) if value else (self._flags & ~TRANSPARENT)

    @property
    def build_quality(self) -> BuildQuality | int:
        """The pending :class:`BuildQuality` of the kd-tree (default MEDIUM;
        coray_geometry_get_build_quality()). Setting calls
        coray_geometry_set_build_quality() with a BuildQuality, its name ("low",
        "medium", "high") or an int; it takes effect at the next :meth:`commit`
        (``info.build_quality`` tells the level of the committed tree).

        Raises InvalidArgument for a value that is not a build quality (the previous
        one stays) or a dead handle.
        """
        out = ffi.new("CorayBuildQuality *")
        check(lib.coray_geometry_get_build_quality(self._ptr, out))
        return enum_or_int(int(out[0]), BuildQuality)

    @build_quality.setter
    def build_quality(self, quality: BuildQuality | str | int) -> None:
        check(lib.coray_geometry_set_build_quality(self._ptr, build_quality_value(quality)))

    def commit(self) -> None:
        """coray_geometry_commit(): validate the buffers and build the kd-tree.

        Degenerate triangles are counted and skipped. On error the previously
        committed state stays usable.

        Raises:
            InvalidArgument: naming the entry ("index buffer entry 4711 = 90000 >=
                vertex count 34835", "vertex 12 has y = nan"), a missing vertex buffer.
            OutOfMemory.
        """
        check(lib.coray_geometry_commit(self._ptr))

    @property
    def info(self) -> GeometryInfo:
        """coray_geometry_get_info(): statistics of the last successful commit."""
        info = ffi.new("CorayGeometryInfo *")
        info.struct_size = ffi.sizeof("CorayGeometryInfo")
        check(lib.coray_geometry_get_info(self._ptr, info))
        return GeometryInfo(info.geometry_id, info.triangle_count, info.degenerate_count,
                            info.vertex_count, info.node_count, info.leaf_count,
                            info.tree_depth, info.byte_size, info.build_seconds,
                            info.build_count, bool(info.committed), info.flags,
                            enum_or_int(int(info.build_quality), BuildQuality))

    @property
    def id(self) -> int:
        """coray_geometry_get_id(): the id reported in hits (0, 1, ... per device)."""
        out = ffi.new("uint32_t *")
        check(lib.coray_geometry_get_id(self._ptr, out))
        return int(out[0])
