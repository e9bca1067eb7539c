"""Rendering (``coray_render``) with a progress callback, and scene files
(``coray_scene_load``)."""
from __future__ import annotations

import dataclasses
import enum
import threading
from dataclasses import dataclass
from typing import Any, Callable, Optional

from coray._ffi import ffi, lib
from coray._values import enum_member, enum_or_int, path_bytes, uint32, vector
from coray.camera import Camera
from coray.device import Device
from coray.errors import check, invalid_argument
from coray.framebuffer import Framebuffer
from coray.scene import Scene
from coray.tonemap import TonemapSettings


def _c_defaults() -> Any:
    settings = ffi.new("CorayRenderSettings *")
    lib.coray_render_settings_init(settings)
    return settings


_D = _c_defaults()


# Every CORAY_AA_* enumerator of the header (UNIFORM, OFF, ADAPTIVE, ADAPTIVE_HIGH, and
# the modes a newer header adds), so that the enum follows coray.h.
AaMode = enum.IntEnum("AaMode", {
    name[len("CORAY_AA_"):]: getattr(lib, name)
    for name in sorted((n for n in dir(lib) if n.startswith("CORAY_AA_") and n != "CORAY_AA_MODE_FORCE32"
                        and isinstance(getattr(lib, n), int)), key=lambda n: getattr(lib, n))
}, module=__name__)
AaMode.__doc__ = """CorayAaMode: UNIFORM (samples_per_pixel stratified jitter samples; 1: the
centre), OFF (one sample at the pixel centre whatever samples_per_pixel says),
ADAPTIVE (more rays only at discontinuities, a 4x visibility map), ADAPTIVE_HIGH (the
same with a 6x visibility map)."""


@dataclass
class RenderSettings:
    """How to render (``CorayRenderSettings``); the defaults are those of
    ``coray_render_settings_init()``.

    Attributes:
        samples_per_pixel: >= 1; 1 samples the pixel centre, more are stratified jitter.
        max_depth: reflection/refraction bounces (0..64).
        seed: the same seed gives the same image at any thread count.
        background: radiance of rays that miss, cd/m^2 (one number or three).
        ambient: a constant term adding ambient * diffuse reflectance, cd/m^2.
        width, height: the suggested framebuffer size (scene files set it), used by
            :func:`render` when it makes the framebuffer.
        aa_mode: an :class:`AaMode` (or its name, or its number); default UNIFORM. A
            value the library does not know is refused by :func:`render`
            (InvalidArgument).
        image_width, image_height, window_x, window_y: a window of a larger image (a
            tile of a frame rendered in pieces, :mod:`coray.distributed`). 0 x 0 (the
            default): the framebuffer is the whole image. Otherwise the image is
            image_width x image_height and the framebuffer holds its pixels from
            (window_x, window_y) on, each bit-identical to the same pixel of the whole
            image; :meth:`window` sets all four.
    """

    samples_per_pixel: int = int(_D.samples_per_pixel)
    max_depth: int = int(_D.max_depth)
    seed: int = int(_D.seed)
    background: tuple[float, float, float] = tuple(_D.background)
    ambient: tuple[float, float, float] = tuple(_D.ambient)
    width: int = int(_D.width)
    height: int = int(_D.height)
    aa_mode: AaMode | int = enum_or_int(_D.aa_mode, AaMode)
    image_width: int = int(_D.image_width)
    image_height: int = int(_D.image_height)
    window_x: int = int(_D.window_x)
    window_y: int = int(_D.window_y)

    def window(self, x: int, y: int, image_width: Optional[int] = None,
               image_height: Optional[int] = None) -> "RenderSettings":
        """A copy that renders the window from pixel (x, y) of an image of
        image_width x image_height (default: this settings' width x height); the
        framebuffer's size is the window's."""
        return dataclasses.replace(
            self, window_x=x, window_y=y,
            image_width=self.width if image_width is None else image_width,
            image_height=self.height if image_height is None else image_height)

    @classmethod
    def _from_c(cls, s: Any) -> "RenderSettings":
        return cls(samples_per_pixel=s.samples_per_pixel, max_depth=s.max_depth, seed=s.seed,
                   background=tuple(s.background), ambient=tuple(s.ambient), width=s.width,
                   height=s.height, aa_mode=enum_or_int(s.aa_mode, AaMode),
                   image_width=s.image_width, image_height=s.image_height,
                   window_x=s.window_x, window_y=s.window_y)

    def _to_c(self) -> Any:
        s = _c_defaults()
        s.samples_per_pixel = uint32(self.samples_per_pixel, "samples_per_pixel")
        s.max_depth = uint32(self.max_depth, "max_depth")
        s.seed = uint32(self.seed, "seed")
        s.background = list(vector(self.background, "background"))
        s.ambient = list(vector(self.ambient, "ambient"))
        s.width = uint32(self.width, "width")
        s.height = uint32(self.height, "height")
        s.aa_mode = uint32(enum_member(self.aa_mode, AaMode, "aa_mode"), "aa_mode")
        s.image_width = uint32(self.image_width, "image_width")
        s.image_height = uint32(self.image_height, "image_height")
        s.window_x = uint32(self.window_x, "window_x")
        s.window_y = uint32(self.window_y, "window_y")
        return s


@dataclass(frozen=True)
class RenderStats:
    """What a render did (``CorayRenderStats``)."""

    seconds: float          #: wall time
    primary_rays: int
    shadow_rays: int
    secondary_rays: int     #: reflection and refraction
    visibility_rays: int = 0  #: adaptive AA: visibility-map samples (id-only rays or rasterized); else 0
    refined_pixels: int = 0   #: adaptive AA: pixels that needed more than their corners

    @property
    def rays(self) -> int:
        """All rays traced."""
        return self.primary_rays + self.shadow_rays + self.secondary_rays


#: A progress callback: called with the fraction of tiles done (0..1), on the thread
#: that called render; returning False cancels.
ProgressCallback = Callable[[float], Optional[bool]]


class _ProgressRelay:
    """What the C progress trampoline reaches through user_data: the Python callable
    (None: none was given) and the exception raised while the render ran (by the
    callable, or a KeyboardInterrupt from Ctrl-C), kept to be re-raised after
    coray_render returns."""

    __slots__ = ("callback", "error", "cancelled", "calls")

    def __init__(self, callback: Optional[ProgressCallback]) -> None:
        self.callback = callback
        self.error: Optional[BaseException] = None
        self.cancelled = False
        self.calls = 0


# The relays of the renders running on each thread, innermost last (a progress
# callback may render too): where the trampoline's onerror puts an exception that
# was raised before the trampoline could catch it.
_running = threading.local()


def _relays() -> list[_ProgressRelay]:
    stack: Optional[list[_ProgressRelay]] = getattr(_running, "relays", None)
    if stack is None:
        stack = _running.relays = []
    return stack


def _trampoline_error(exc_type: type, exc_value: Optional[BaseException], traceback: Any) -> int:
    """onerror of the trampoline: an exception raised in the trampoline outside its
    try, typically the KeyboardInterrupt of a SIGINT that arrived while the GIL was
    released and that Python raises as the trampoline starts. It is kept like one from
    the callable, and the render is cancelled (1) instead of cffi printing it and
    going on."""
    stack = _relays()
    if stack and stack[-1].error is None:
        stack[-1].error = exc_value if exc_value is not None else exc_type()
    return 1


@ffi.def_extern(onerror=_trampoline_error)
def _coray_progress_trampoline(user_data: Any, fraction: float) -> int:
    """The C progress callback of every render, with or without a Python callable: 0
    to go on, 1 to cancel. It runs on the thread that called coray_render, holding
    the GIL, after each tile that thread finishes; so Python handles a pending signal
    there (Ctrl-C: KeyboardInterrupt), which cancels the render within about one
    tile. No exception crosses into C: one raised by the callable (or by Python as
    the trampoline runs) cancels the render and is kept."""
    relay: _ProgressRelay = ffi.from_handle(user_data)
    if relay.error is not None or relay.cancelled:
        return 1
    if relay.callback is None:
        return 0
    try:
        relay.calls += 1
        result = relay.callback(float(fraction))
    except BaseException as error:  # noqa: B902 - KeyboardInterrupt too: it must not reach C
        relay.error = error
        return 1
    if result is not None and not result:
        relay.cancelled = True
        return 1
    return 0


def render(scene: Scene, camera: Camera, framebuffer: Optional[Framebuffer] = None,
           settings: Optional[RenderSettings] = None,
           progress: Optional[ProgressCallback] = None) -> tuple[Framebuffer, RenderStats]:
    """coray_render(): render the committed scene through camera.

    Args:
        scene: a committed :class:`Scene`.
        camera: a :class:`Camera` (copied when the render starts).
        framebuffer: where to render (every pixel and AOV plane is written); None
            makes one of settings.width x settings.height on the scene's device.
        settings: :class:`RenderSettings` (None: defaults).
        progress: called with the fraction of tiles done, on this thread, at least
            once per finished batch of tiles and last with 1.0. Returning False (any
            false value but None) cancels the render. An exception it raises cancels
            the render too, and is re-raised here once coray_render has returned.
            With or without it, Ctrl-C (SIGINT) during the render cancels it within
            about one tile and raises KeyboardInterrupt here, when the render runs on
            the main thread (where Python handles signals).

    Returns:
        (framebuffer, stats): the framebuffer and a :class:`RenderStats`.

    Raises:
        InvalidOperation: the scene was never committed, a commit is swapping, or the
            framebuffer is in use by another render, tone mapping or write.
        InvalidArgument: dead handles, objects of another device, a bad setting named.
        Cancelled: the callback asked to stop (the framebuffer then holds the finished
            tiles, the others are cleared).
        KeyboardInterrupt: Ctrl-C during the render (the framebuffer as for Cancelled).
    """
    if not isinstance(scene, Scene):
        invalid_argument(f"scene = {scene!r} is not a coray.Scene")
    if not isinstance(camera, Camera):
        invalid_argument(f"camera = {camera!r} is not a coray.Camera")
    if settings is not None and not isinstance(settings, RenderSettings):
        invalid_argument(f"settings = {settings!r} is not a coray.RenderSettings or None")
    if progress is not None and not callable(progress):
        invalid_argument(f"progress = {progress!r} is not callable")
    c_settings = settings._to_c() if settings is not None else ffi.NULL
    if framebuffer is None:
        used = settings if settings is not None else RenderSettings()
        framebuffer = Framebuffer(scene.device, used.width, used.height)
    elif not isinstance(framebuffer, Framebuffer):
        invalid_argument(f"framebuffer = {framebuffer!r} is not a coray.Framebuffer or None")
    stats = ffi.new("CorayRenderStats *")
    stats.struct_size = ffi.sizeof("CorayRenderStats")
    # Every render goes through the trampoline, so that Ctrl-C cancels it (see
    # _coray_progress_trampoline) even without a progress callable.
    relay = _ProgressRelay(progress)
    handle = ffi.new_handle(relay)  # alive until coray_render returns
    stack = _relays()
    stack.append(relay)
    try:
        status = lib.coray_render(scene.handle, camera.handle, framebuffer.handle, c_settings,
                                  lib._coray_progress_trampoline, handle, stats)
    finally:
        stack.pop()
    if relay.error is not None:
        error, relay.error = relay.error, None
        raise error
    check(status)
    return framebuffer, RenderStats(stats.seconds, stats.primary_rays, stats.shadow_rays,
                                    stats.secondary_rays, stats.visibility_rays,
                                    stats.refined_pixels)


class LoadedScene:
    """What :func:`load_scene` read: a committed :attr:`scene`, the file's
    :attr:`camera` (or one framing the scene), its :attr:`settings`
    (:class:`RenderSettings`) and :attr:`tonemap` (:class:`TonemapSettings`).

    :meth:`close` (or the end of a ``with`` block) releases the scene and the camera,
    and the device if :func:`load_scene` made it.
    """

    def __init__(self, device: Device, scene: Scene, camera: Camera, settings: RenderSettings,
                 tonemap: TonemapSettings, path: str, owns_device: bool) -> None:
        self.device = device
        self.scene = scene
        self.camera = camera
        self.settings = settings
        self.tonemap = tonemap
        self.path = path
        self._owns_device = owns_device

    def render(self, framebuffer: Optional[Framebuffer] = None,
               settings: Optional[RenderSettings] = None,
               progress: Optional[ProgressCallback] = None, **overrides: Any) -> tuple[Framebuffer, RenderStats]:
        """:func:`render` of the scene through its camera, with the file's settings
        (or settings) and keyword overrides of any :class:`RenderSettings` field
        (``loaded.render(width=160, height=120)``)."""
        base = settings if settings is not None else self.settings
        try:
            used = dataclasses.replace(base, **overrides)
        except TypeError as error:
            raise TypeError(f"LoadedScene.render(): {error} (fields: "
                            f"{', '.join(f.name for f in dataclasses.fields(RenderSettings))})") from None
        return render(self.scene, self.camera, framebuffer, used, progress)

    def close(self) -> None:
        """Release the camera and the scene (and the device when it was made here)."""
        for obj in (self.camera, self.scene) + ((self.device,) if self._owns_device else ()):
            if not obj.released:
                obj.release()

    def __enter__(self) -> "LoadedScene":
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()

    def __repr__(self) -> str:
        return (f"<coray.LoadedScene {self.path!r} {self.settings.width}x{self.settings.height}"
                f" spp={self.settings.samples_per_pixel}>")


def load_scene(path: Any, device: Optional[Device] = None) -> LoadedScene:
    """coray_scene_load(): read a scene file (.json coray's format, .gltf/.glb glTF 2.0
    with KHR_lights_punctual, .obj with its .mtl) into a new committed scene.

    Args:
        path: a str or os.PathLike.
        device: the device to load into; None makes one (owned by the result).

    Returns:
        a :class:`LoadedScene` (scene, camera, settings, tonemap).

    Raises:
        IOError: a file (the scene, or a mesh or texture it names) cannot be read;
            ``filename`` is path, and a missing scene file raises
            :class:`coray.FileNotFound` (a FileNotFoundError).
        ParseError: bad syntax or values; the message names the file, the position and
            the problem. On any error nothing is created.
    """
    name = path_bytes(path)
    owns_device = device is None
    if device is None:
        device = Device()
    elif not isinstance(device, Device):
        invalid_argument(f"device = {device!r} is not a coray.Device or None")
    try:
        out_scene = ffi.new("CorayScene *")
        out_camera = ffi.new("CorayCamera *")
        settings = ffi.new("CorayRenderSettings *")
        settings.struct_size = ffi.sizeof("CorayRenderSettings")
        tonemap = ffi.new("CorayTonemapDesc *")
        tonemap.struct_size = ffi.sizeof("CorayTonemapDesc")
        check(lib.coray_scene_load(device.handle, name, out_scene, out_camera, settings, tonemap),
              filename=path)
    except BaseException:
        if owns_device:
            device.release()
        raise
    scene = Scene._adopt_raw(device, out_scene[0])
    camera = Camera._adopt_raw(device, out_camera[0])
    return LoadedScene(device, scene, camera, RenderSettings._from_c(settings),
                       TonemapSettings._from_c(tonemap), name.decode("utf-8", "replace"), owns_device)
