"""Instance: a geometry placed in a scene with an affine world_from_object transform."""
from __future__ import annotations

from typing import Any, Optional

import numpy as np

from coray._ffi import ffi, lib
from coray._handle import Handle
from coray.device import Device
from coray.errors import check, invalid_argument
from coray.geometry import Geometry
from coray.material import Material

#: The identity world_from_object transform as a (3, 4) float32 array.
IDENTITY = np.hstack([np.eye(3, dtype=np.float32), np.zeros((3, 1), dtype=np.float32)])


def _as_transform(transform: Any) -> np.ndarray:
    """A C-contiguous (3, 4) float32 copy of a (3, 4), (12,) or affine (4, 4) matrix."""
    matrix = np.array(transform, dtype=np.float32)
    if matrix.shape == (4, 4):
        if not np.array_equal(matrix[3], np.array([0, 0, 0, 1], dtype=np.float32)):
            invalid_argument(f"transform bottom row = {matrix[3].tolist()} is not [0, 0, 0, 1]:"
                             " not an affine map")
        matrix = matrix[:3]
    elif matrix.shape == (12,):
        matrix = matrix.reshape(3, 4)
    elif matrix.shape != (3, 4):
        invalid_argument(f"transform.shape = {matrix.shape} is not (3, 4), (12,) or (4, 4)")
    return np.ascontiguousarray(matrix)


class Instance(Handle):
    """An instance of a geometry (``coray_instance_create``, which retains the
    geometry in C; this object also keeps the Python Geometry).

    Args:
        device: the device of the geometry.
        geometry: the mesh; it must be committed by the time a scene using the
            instance commits.
        transform: the world_from_object matrix (see :attr:`transform`); identity
            when None.
        material: the instance's own material (see :attr:`material`); None uses the
            geometry's.

    Raises:
        InvalidArgument: dead handles, or a geometry of another device.
    """

    _C_TYPE = "CorayInstance"

    def __init__(self, device: Device, geometry: Geometry, transform: Optional[Any] = None, *,
                 material: Optional[Material] = None) -> None:
        super().__init__()
        if not isinstance(device, Device):
            invalid_argument(f"device = {device!r} is not a coray.Device")
        if not isinstance(geometry, Geometry):
            invalid_argument(f"geometry = {geometry!r} is not a coray.Geometry")
        out = ffi.new("CorayInstance *")
        check(lib.coray_instance_create(device.handle, geometry.handle, out))
        self._adopt(out[0])
        self.device: Device = device
        self.geometry: Optional[Geometry] = geometry
        self._material: Optional[Material] = None
        if transform is not None:
            self.transform = transform
        if material is not None:
            self.material = material

    @classmethod
    def _adopt_raw(cls, device: Device, raw: Any) -> "Instance":
        """An Instance owning the reference coray_scene_get_instance() returned: one
        a scene holds (a loaded scene's, say). Its geometry lives in C only
        (:attr:`geometry` is None) and :attr:`material` reads None until set from
        Python; :attr:`transform` reads and sets the C instance's."""
        instance = cls.__new__(cls)
        Handle.__init__(instance)
        instance._adopt(raw)
        instance.device = device
        instance.geometry = None
        instance._material = None
        return instance

    @property
    def material(self) -> Optional[Material]:
        """The instance's own material, overriding its geometry's (None: use the
        geometry's, or, for an instance from :meth:`coray.Scene.instance`, not set
        from Python); setting calls coray_instance_set_material(), effective at the
        next scene commit. Raises InvalidArgument for a dead material or one of
        another device."""
        return self._material

    @material.setter
    def material(self, material: Optional[Material]) -> None:
        if material is not None and not isinstance(material, Material):
            invalid_argument(f"material = {material!r} is not a coray.Material or None")
        check(lib.coray_instance_set_material(self._ptr, material.handle if material is not None else ffi.NULL))
        self._material = material

    @property
    def transform(self) -> np.ndarray:
        """The pending world_from_object transform, a (3, 4) float32 array (row-major:
        p_world = M[:, :3] @ p_object + M[:, 3]); coray_instance_get_transform().

        Setting (coray_instance_set_transform) accepts (3, 4), (12,) or an affine
        (4, 4). It takes effect at the next commit of each scene holding the
        instance. Raises InvalidArgument for a non-finite entry or a singular
        matrix (the previous transform stays).
        """
        out = np.empty((3, 4), dtype=np.float32)
        check(lib.coray_instance_get_transform(self._ptr, ffi.from_buffer("float[]", out,
                                                                          require_writable=True)))
        return out

    @transform.setter
    def transform(self, transform: Any) -> None:
        matrix = _as_transform(transform)
        check(lib.coray_instance_set_transform(self._ptr, ffi.from_buffer("float[]", matrix)))
