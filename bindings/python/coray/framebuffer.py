"""Framebuffer: the rendered image in physical units, its AOV planes as NumPy views,
tone mapping and EXR/PNG output."""
from __future__ import annotations

import enum
from typing import Any, Iterable, Optional

import numpy as np

from coray._ffi import ffi, lib
from coray._handle import Handle
from coray._values import path_bytes, uint32
from coray.device import Device
from coray.errors import check, invalid_argument
from coray.tonemap import TonemapSettings, tonemap_desc


class Plane(enum.IntFlag):
    """CorayFramebufferPlane: the AOV planes a framebuffer may have besides RGBA
    (combine with ``|``)."""

    DEPTH = lib.CORAY_PLANE_DEPTH                #: 1 float: t of the primary hit (+inf: none)
    NORMAL = lib.CORAY_PLANE_NORMAL              #: 3 floats: world shading normal
    ALBEDO = lib.CORAY_PLANE_ALBEDO              #: 3 floats: diffuse reflectance
    PRIMITIVE_ID = lib.CORAY_PLANE_PRIMITIVE_ID  #: 1 uint32 (INVALID_ID: none)


#: Every AOV plane.
ALL_AOVS = Plane.DEPTH | Plane.NORMAL | Plane.ALBEDO | Plane.PRIMITIVE_ID

# plane -> (components, NumPy type string)
_LAYOUT = {
    lib.CORAY_PLANE_RGBA: (4, "<f4"),
    lib.CORAY_PLANE_DEPTH: (1, "<f4"),
    lib.CORAY_PLANE_NORMAL: (3, "<f4"),
    lib.CORAY_PLANE_ALBEDO: (3, "<f4"),
    lib.CORAY_PLANE_PRIMITIVE_ID: (1, "<u4"),
}


def _aov_bits(aovs: Any) -> int:
    """AOV bits from a Plane/int bit set, or an iterable of Plane members and names
    ("depth", "normal", "albedo", "primitive_id")."""
    if isinstance(aovs, bool):
        invalid_argument(f"aovs = {aovs!r} is not a set of planes")
    if isinstance(aovs, int):
        return uint32(int(aovs), "aovs")
    if isinstance(aovs, str):
        aovs = [aovs]
    bits = 0
    try:
        items = list(aovs)
    except TypeError:
        invalid_argument(f"aovs = {aovs!r} is not a Plane, an int or an iterable of planes")
    for item in items:
        if isinstance(item, Plane):
            bits |= int(item)
        elif isinstance(item, str):
            key = item.strip().upper().replace("-", "_").replace(" ", "_")
            if key not in Plane.__members__:
                invalid_argument(f"aovs entry {item!r} is not a plane "
                                 f"({', '.join(m.lower() for m in Plane.__members__)})")
            bits |= int(Plane.__members__[key])
        elif isinstance(item, int) and not isinstance(item, bool):
            bits |= uint32(item, "aovs entry")
        else:
            invalid_argument(f"aovs entry {item!r} is not a plane")
    return bits


class _MappedPlane:
    """The owner of one mapped plane, the ``.base`` of its NumPy view.

    It holds a C reference to the framebuffer (``coray_retain``), so the memory the
    view shows stays valid as long as the view, even after the Framebuffer object is
    released; ``framebuffer`` is the Python owner.
    """

    def __init__(self, framebuffer: "Framebuffer", plane: int) -> None:
        data = ffi.new("void **")
        stride = ffi.new("size_t *")
        check(lib.coray_framebuffer_map(framebuffer.handle, plane, data, stride))
        check(lib.coray_retain(framebuffer.handle))
        self._reference = ffi.gc(ffi.cast("CorayFramebuffer", framebuffer.handle), lib.coray_release)
        self.framebuffer = framebuffer
        self.plane = plane
        self.row_stride = int(stride[0])
        width, height, _ = framebuffer._size()
        components, typestr = _LAYOUT[plane]
        item = np.dtype(typestr).itemsize
        shape: tuple[int, ...] = (height, width) if components == 1 else (height, width, components)
        strides: tuple[int, ...] = (self.row_stride, item) if components == 1 else \
            (self.row_stride, components * item, item)
        self.__array_interface__ = {
            "version": 3, "shape": shape, "typestr": typestr, "strides": strides,
            "data": (int(ffi.cast("uintptr_t", data[0])), False),
        }


class Framebuffer(Handle):
    """A framebuffer (``coray_framebuffer_create``): width x height pixels of linear
    RGB in cd/m^2 plus coverage alpha, and optionally AOV planes.

    Args:
        device: the owning device.
        width, height: pixels, each 1..65536.
        aovs: the AOV planes: a :class:`Plane` bit set, an int, or an iterable of
            planes or names ("depth", "normal", "albedo", "primitive_id").

    Raises InvalidArgument for a size outside 1..65536 or unknown plane bits.

    The planes are NumPy views of the framebuffer's memory, without copies
    (:attr:`rgba`, :attr:`depth`, :attr:`normal`, :attr:`albedo`,
    :attr:`primitive_id`): writing to a view writes the framebuffer. Do not read them
    while a render into this framebuffer runs.
    """

    _C_TYPE = "CorayFramebuffer"

    def __init__(self, device: Device, width: int, height: int, aovs: Any = 0) -> None:
        super().__init__()
        if not isinstance(device, Device):
            invalid_argument(f"device = {device!r} is not a coray.Device")
        w, h = uint32(width, "width"), uint32(height, "height")
        bits = _aov_bits(aovs)
        out = ffi.new("CorayFramebuffer *")
        check(lib.coray_framebuffer_create(device.handle, w, h, bits, out))
        self._adopt(out[0])
        self.device: Device = device

    def _size(self) -> tuple[int, int, int]:
        width, height, aovs = ffi.new("uint32_t *"), ffi.new("uint32_t *"), ffi.new("uint32_t *")
        check(lib.coray_framebuffer_get_size(self._ptr, width, height, aovs))
        return int(width[0]), int(height[0]), int(aovs[0])

    @property
    def width(self) -> int:
        """Width in pixels (coray_framebuffer_get_size)."""
        return self._size()[0]

    @property
    def height(self) -> int:
        """Height in pixels."""
        return self._size()[1]

    @property
    def size(self) -> tuple[int, int]:
        """(width, height)."""
        width, height, _ = self._size()
        return width, height

    @property
    def shape(self) -> tuple[int, int]:
        """(height, width): the first two axes of every plane view."""
        width, height, _ = self._size()
        return height, width

    @property
    def aovs(self) -> Plane:
        """The AOV planes it has."""
        return Plane(self._size()[2])

    def plane(self, plane: int) -> np.ndarray:
        """coray_framebuffer_map(): a zero-copy view of one plane (a CorayFramebufferPlane
        value) honouring its row stride: (H, W, components) or (H, W) for one component.

        The view's ``.base`` owns a reference to the framebuffer, so its memory stays
        valid while the view lives. Raises InvalidArgument for a plane the framebuffer
        lacks.
        """
        if int(plane) not in _LAYOUT:
            invalid_argument(f"plane = {plane!r} is not a CorayFramebufferPlane")
        return np.asarray(_MappedPlane(self, int(plane)))

    @property
    def rgba(self) -> np.ndarray:
        """(H, W, 4) float32 view of linear RGB in cd/m^2 and alpha; row 0 is the top."""
        return self.plane(lib.CORAY_PLANE_RGBA)

    @property
    def depth(self) -> np.ndarray:
        """(H, W) float32 view: t of the primary hit (+inf where none)."""
        return self.plane(lib.CORAY_PLANE_DEPTH)

    @property
    def normal(self) -> np.ndarray:
        """(H, W, 3) float32 view: world shading normals."""
        return self.plane(lib.CORAY_PLANE_NORMAL)

    @property
    def albedo(self) -> np.ndarray:
        """(H, W, 3) float32 view: diffuse reflectance."""
        return self.plane(lib.CORAY_PLANE_ALBEDO)

    @property
    def primitive_id(self) -> np.ndarray:
        """(H, W) uint32 view: the primitive id of the primary hit (INVALID_ID: none)."""
        return self.plane(lib.CORAY_PLANE_PRIMITIVE_ID)

    def luminance(self) -> np.ndarray:
        """A new (H, W) float32 array: the Rec.709 luminance Y of the RGB plane in
        cd/m^2 (0.2126 R + 0.7152 G + 0.0722 B)."""
        rgb = self.rgba[..., :3]
        return (rgb @ np.array([0.2126, 0.7152, 0.0722], dtype=np.float32)).astype(np.float32)

    def tonemap(self, settings: Optional[TonemapSettings] = None, *, out: Optional[np.ndarray] = None,
                **fields: Any) -> np.ndarray:
        """coray_framebuffer_tonemap_rgba8(): an (H, W, 4) uint8 array of display values.

        settings: :class:`TonemapSettings` (None: defaults); keyword fields replace
        some of them (``fb.tonemap(operator="exposure", exposure_ev=-2)``). out, if
        given, is an (H, W, 4) uint8 array with packed rows, written in place.

        Raises InvalidArgument for a bad setting (named), InvalidOperation while a
        render into the framebuffer runs.
        """
        desc = tonemap_desc(settings, fields)
        height, width = self.shape
        if out is None:
            out = np.empty((height, width, 4), dtype=np.uint8)
        elif not isinstance(out, np.ndarray) or out.dtype != np.uint8 or out.shape != (height, width, 4):
            invalid_argument(f"out must be a uint8 array of shape {(height, width, 4)}")
        elif out.strides[1:] != (4, 1) or out.strides[0] < 4 * width or not out.flags.writeable:
            invalid_argument("out must be writeable with packed pixels (strides (row, 4, 1))")
        pointer = ffi.cast("uint8_t *", out.__array_interface__["data"][0])
        check(lib.coray_framebuffer_tonemap_rgba8(self._ptr, desc, pointer, out.strides[0]))
        return out

    def write_exr(self, path: Any, half: bool = True, aovs: bool = False) -> None:
        """coray_framebuffer_write_exr(): an OpenEXR file of linear cd/m^2, in 16-bit
        half (half=True) or 32-bit float channels, with every AOV plane as a layer when
        aovs is true. Raises :class:`coray.IOError` (``filename``: path) naming the path
        when it cannot be written (:class:`coray.FileNotFound` if its folder is missing)."""
        flags = (0 if half else lib.CORAY_EXR_FLOAT) | (lib.CORAY_EXR_AOVS if aovs else 0)
        check(lib.coray_framebuffer_write_exr(self._ptr, path_bytes(path), flags),
              filename=path, writing=True)

    def write_png(self, path: Any, tonemap: Optional[TonemapSettings] = None, **fields: Any) -> None:
        """coray_framebuffer_write_png(): tone map (tonemap None: defaults; keyword
        fields replace some settings) and write an 8-bit PNG. Raises
        :class:`coray.IOError` (``filename``: path) naming the path when it cannot be
        written."""
        desc = tonemap_desc(tonemap, fields)
        check(lib.coray_framebuffer_write_png(self._ptr, path_bytes(path), desc),
              filename=path, writing=True)


def aovs_from(items: Iterable[Any]) -> int:
    """The AOV bits of an iterable of planes or names (as Framebuffer's aovs)."""
    return _aov_bits(items)
