"""Texture: an image with its mip pyramid, for a material's diffuse map."""
from __future__ import annotations

import enum
import os
from typing import Any, Optional

import numpy as np

from coray._ffi import ffi, lib
from coray._handle import Handle
from coray._values import enum_member, path_bytes
from coray.device import Device
from coray.errors import check, invalid_argument


class TextureEncoding(enum.IntEnum):
    """CorayTextureEncoding: how 8/16-bit texels (PNG, JPEG) are read; float images
    (HDR, EXR, arrays) are always linear."""

    SRGB = lib.CORAY_TEXTURE_SRGB      #: a colour map: RGB decoded from sRGB
    LINEAR = lib.CORAY_TEXTURE_LINEAR  #: a data map: values as stored


class TextureWrap(enum.IntEnum):
    """CorayTextureWrap: what texture coordinates outside [0, 1) do, per axis."""

    REPEAT = lib.CORAY_TEXTURE_WRAP_REPEAT
    CLAMP = lib.CORAY_TEXTURE_WRAP_CLAMP


def _texel_array(array: Any) -> tuple[np.ndarray, int]:
    """An (H, W, 4) float32 array whose rows C can read (texels packed within a row,
    rows stride_bytes apart), and that stride. (H, W, 3) gets alpha 1."""
    if not isinstance(array, np.ndarray):
        try:
            array = np.asarray(array, dtype=np.float32)
        except (TypeError, ValueError) as error:
            invalid_argument(f"array is not an (H, W, 4) array of numbers ({error})")
    if array.ndim != 3 or array.shape[2] not in (3, 4):
        invalid_argument(f"array.shape = {array.shape} is not (H, W, 4) (or (H, W, 3))")
    if array.dtype.kind not in "fiu":
        invalid_argument(f"array.dtype = {array.dtype} is not a number type")
    if array.shape[2] == 3:
        alpha = np.ones(array.shape[:2] + (1,), dtype=np.float32)
        array = np.concatenate([array.astype(np.float32), alpha], axis=2)
    if array.dtype != np.float32:
        array = array.astype(np.float32)
    row, texel, channel = array.strides
    if array.size and (channel != 4 or texel != 16 or row < 16 * array.shape[1] or row % 4):
        array = np.ascontiguousarray(array)
        row = array.strides[0]
    return array, (row if array.shape[0] > 1 else 16 * array.shape[1])


class Texture(Handle):
    """A texture (``CorayTexture``): level 0 in linear float RGBA and its mip pyramid,
    box-filtered down to 1x1.

    ``Texture(device, source)`` reads an image file when source is a path (str or
    os.PathLike; see :meth:`from_file`, which also takes the encoding) and takes the
    texels of an (H, W, 4) array otherwise (see :meth:`from_array`).

    Use it as a material's ``diffuse_texture``; the material keeps it alive. Wrap
    modes (:meth:`set_wrap`) start as repeat and, like every material parameter,
    reach a scene at its next commit.
    """

    _C_TYPE = "CorayTexture"

    def __init__(self, device: Device, source: Any,
                 encoding: TextureEncoding | str | int = TextureEncoding.SRGB) -> None:
        super().__init__()
        if not isinstance(device, Device):
            invalid_argument(f"device = {device!r} is not a coray.Device")
        out = ffi.new("CorayTexture *")
        if isinstance(source, (str, bytes, os.PathLike)):
            name = path_bytes(source)
            value = enum_member(encoding, TextureEncoding, "encoding")
            check(lib.coray_texture_create_from_file(device.handle, name, value, out), filename=source)
        else:
            texels, stride = _texel_array(source)
            height, width = texels.shape[:2]
            # The address of the first texel: rows may be strided, which ffi.from_buffer
            # refuses; the array stays referenced until the call (which copies) returns.
            data = ffi.cast("const float *", texels.__array_interface__["data"][0]) if texels.size else ffi.NULL
            check(lib.coray_texture_create_from_rgba32f(device.handle, width, height, data, stride, out))
        self._init_owned(device, out[0])

    def _init_owned(self, device: Device, raw: Any) -> None:
        self._adopt(raw)
        self.device: Device = device
        self._wrap = (TextureWrap.REPEAT, TextureWrap.REPEAT)

    @classmethod
    def from_file(cls, device: Device, path: Any,
                  encoding: TextureEncoding | str | int = TextureEncoding.SRGB) -> "Texture":
        """coray_texture_create_from_file(): read a PNG, JPEG, Radiance HDR or OpenEXR
        image (recognised by its bytes) and build its mip pyramid.

        Args:
            device: the owning device.
            path: a str or os.PathLike.
            encoding: :class:`TextureEncoding` (or "srgb" / "linear") for 8/16-bit files.

        Raises:
            IOError: the file cannot be opened or read (the message names the path).
            ParseError: it is not a decodable image.
            InvalidArgument: a bad encoding, a dead device.
        """
        if not isinstance(path, (str, bytes, os.PathLike)):
            invalid_argument(f"path = {path!r} is not a str or os.PathLike")
        return cls(device, path, encoding)

    @classmethod
    def from_array(cls, device: Device, array: Any) -> "Texture":
        """coray_texture_create_from_rgba32f(): a texture from linear float RGBA texels,
        an (H, W, 4) array (row 0 is the image's top; (H, W, 3) gets alpha 1; other
        number types are converted). The texels are copied; rows may be strided.

        Raises:
            InvalidArgument: a wrong shape or type, a size below 1x1 or above 2^28
                texels, a non-finite texel (named by x, y and channel).
        """
        if isinstance(array, (str, bytes, os.PathLike)):
            invalid_argument(f"array = {array!r} is a path, not an (H, W, 4) array (use from_file)")
        return cls(device, array)

    @classmethod
    def _from_borrowed(cls, device: Device, raw: Any) -> "Texture":
        """A Texture owning a new reference to a handle the library lent (coray_retain)."""
        check(lib.coray_retain(raw))
        texture = cls.__new__(cls)
        Handle.__init__(texture)
        texture._init_owned(device, ffi.cast("CorayTexture", raw))
        return texture

    def _size(self) -> tuple[int, int, int]:
        width, height, levels = ffi.new("uint32_t *"), ffi.new("uint32_t *"), ffi.new("uint32_t *")
        check(lib.coray_texture_get_size(self._ptr, width, height, levels))
        return int(width[0]), int(height[0]), int(levels[0])

    @property
    def size(self) -> tuple[int, int]:
        """coray_texture_get_size(): (width, height) of level 0."""
        width, height, _ = self._size()
        return width, height

    @property
    def width(self) -> int:
        """Width of level 0 in texels."""
        return self._size()[0]

    @property
    def height(self) -> int:
        """Height of level 0 in texels."""
        return self._size()[1]

    @property
    def levels(self) -> int:
        """Number of mip levels (level 0 down to 1x1)."""
        return self._size()[2]

    def set_wrap(self, wrap_u: TextureWrap | str | int,
                 wrap_v: Optional[TextureWrap | str | int] = None) -> None:
        """coray_texture_set_wrap(): wrap modes per axis (wrap_v defaults to wrap_u);
        they take effect at the next commit of the scenes using the texture.

        Raises InvalidArgument for a value that is not a CorayTextureWrap.
        """
        u = enum_member(wrap_u, TextureWrap, "wrap_u")
        v = enum_member(wrap_u if wrap_v is None else wrap_v, TextureWrap, "wrap_v")
        check(lib.coray_texture_set_wrap(self._ptr, u, v))
        self._wrap = (TextureWrap(u), TextureWrap(v))

    @property
    def wrap(self) -> tuple[TextureWrap, TextureWrap]:
        """The pending (wrap_u, wrap_v); setting takes one mode or a pair."""
        return self._wrap

    @wrap.setter
    def wrap(self, value: Any) -> None:
        if isinstance(value, (tuple, list)):
            if len(value) != 2:
                invalid_argument(f"wrap = {value!r} is not one mode or (wrap_u, wrap_v)")
            self.set_wrap(value[0], value[1])
        else:
            self.set_wrap(value)
