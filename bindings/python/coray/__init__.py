"""coray: Python binding of the coray ray tracing library (cffi over its C API).

Example::

    import numpy as np
    import coray

    with coray.Device() as device:
        mesh = coray.Geometry(device)
        mesh.set_vertices(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float32))
        mesh.set_indices(np.array([[0, 1, 2]], np.uint32))
        mesh.commit()
        scene = coray.Scene(device)
        scene.attach(coray.Instance(device, mesh))
        scene.commit()
        hit = scene.intersect(coray.Ray(org=(0.2, 0.2, 1), dir=(0, 0, -1)))
        hits = scene.intersect_rays(coray.make_rays(origins, directions))

    # Rendering a scene file to EXR and PNG:
    with coray.load_scene("scenes/demo.json") as loaded:
        framebuffer, stats = loaded.render(width=320, height=240,
                                           progress=lambda f: print(f"{f:4.0%}", end="\r"))
        framebuffer.write_exr("demo.exr")
        framebuffer.write_png("demo.png", loaded.tonemap)
        centre = framebuffer.rgba[120, 160]        # a zero-copy NumPy view, cd/m^2

At import the library's version is checked against the header the binding was
built with (same major version, library minor >= header minor).
"""
from __future__ import annotations

from coray._ffi import ffi, lib


def _split(number: int) -> tuple[int, int, int]:
    return number // 10000, number // 100 % 100, number % 100


def _check_version() -> tuple[int, int]:
    header = int(lib.CORAY_VERSION_NUMBER)
    library = int(lib.coray_version_number())
    header_major, header_minor, _ = _split(header)
    library_major, library_minor, _ = _split(library)
    if library_major != header_major or library_minor < header_minor:
        raise ImportError(
            f"coray: the library libcoray is version {library} "
            f"({ffi.string(lib.coray_version()).decode()}) but the binding was built "
            f"against coray.h version {header} "
            f"({ffi.string(lib.CORAY_VERSION_STRING).decode()}); they need the same "
            "major version and a library minor version >= the header's. Rebuild the "
            "binding against this library (bindings/python/run_tests.sh)."
        )
    return header, library


header_version_number, version_number = _check_version()

from coray.device import ISA_NAMES, Device, Isa  # noqa: E402
from coray.errors import (Cancelled, CancelledError, Error, FileNotFound,  # noqa: E402
                          InternalError, InvalidArgument, InvalidOperation, IOError, IoError,
                          IOError_, IsADirectory, NotADirectory, OutOfMemory, ParseError,
                          PermissionDenied, Status, Unsupported, check, status_name)
from coray.texture import Texture, TextureEncoding, TextureWrap  # noqa: E402
from coray.material import Material, MaterialParams, MaterialType  # noqa: E402
from coray.daylight import Daylight, DaylightInfo, daylight_compute  # noqa: E402
from coray.light import Light, LightParams, LightType  # noqa: E402
from coray.camera import Camera, CameraParams, CameraType  # noqa: E402
from coray.tonemap import OutputEncoding, TonemapOperator, TonemapSettings  # noqa: E402
from coray.framebuffer import ALL_AOVS, Framebuffer, Plane  # noqa: E402
from coray.geometry import OPAQUE, TRANSPARENT, BuildQuality, Geometry, GeometryInfo  # noqa: E402
from coray.instance import IDENTITY, Instance  # noqa: E402
from coray.rays import (HIT_DTYPE, INVALID_ID, MISS_RECORD, RAY_DTYPE, Hit, Ray,  # noqa: E402
                        make_rays, offset_ray_origins, rays_from)
from coray.scene import (DEFAULT, DYNAMIC, FAST_TRIANGLES, MAX_COORDINATE, PACKET_WIDTHS,  # noqa: E402
                         ROBUST, HitList, Scene, SceneInfo, iter_packets)
from coray.render import (AaMode, LoadedScene, ProgressCallback, RenderSettings,  # noqa: E402
                          RenderStats, load_scene, render)

#: The version string of the coray.h the binding was built against.
header_version: str = ffi.string(lib.CORAY_VERSION_STRING).decode()

#: CorayIsa values by config name.
ISA_SCALAR, ISA_SSE4, ISA_AVX2, ISA_AVX512 = Isa.SCALAR, Isa.SSE4, Isa.AVX2, Isa.AVX512


def version() -> str:
    """coray_version(): the library's version string, e.g. "0.1.0"."""
    return ffi.string(lib.coray_version()).decode()


__version__ = version()

__all__ = [
    "ALL_AOVS", "AaMode", "BuildQuality", "Camera", "CameraParams", "CameraType", "Cancelled", "CancelledError",
    "DEFAULT", "Daylight", "DaylightInfo", "DYNAMIC", "Device", "Error", "FAST_TRIANGLES", "FileNotFound", "Framebuffer", "Geometry", "GeometryInfo",
    "HIT_DTYPE", "Hit", "HitList", "IDENTITY", "INVALID_ID", "ISA_AVX2", "ISA_AVX512",
    "ISA_NAMES", "ISA_SCALAR", "ISA_SSE4", "IOError", "IOError_", "Instance", "InternalError",
    "InvalidArgument", "InvalidOperation", "IoError", "IsADirectory", "Isa", "Light", "LightParams",
    "LightType", "LoadedScene", "MISS_RECORD", "Material", "MaterialParams", "MaterialType",
    "NotADirectory", "OPAQUE", "OutOfMemory", "OutputEncoding", "PACKET_WIDTHS", "ParseError", "PermissionDenied", "Plane",
    "MAX_COORDINATE", "ProgressCallback", "RAY_DTYPE", "ROBUST", "Ray", "RenderSettings", "RenderStats",
    "Scene", "SceneInfo", "Status", "TRANSPARENT", "Texture", "TextureEncoding",
    "TextureWrap", "TonemapOperator", "TonemapSettings", "Unsupported", "check",
    "daylight_compute", "header_version", "header_version_number", "iter_packets", "load_scene", "make_rays",
    "offset_ray_origins", "rays_from", "render", "status_name", "version", "version_number",
]
