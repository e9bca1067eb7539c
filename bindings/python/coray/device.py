"""Device: the root object; it chooses the query kernels (ISA) and owns the rest."""
from __future__ import annotations

import enum
import sys
import traceback
from typing import Any, Callable, Optional

from coray._ffi import ffi, lib
from coray._handle import Handle
from coray.errors import Status, check, invalid_argument


class Isa(enum.IntEnum):
    """CorayIsa: instruction sets of the query kernels; the value is the SIMD width."""

    SCALAR = lib.CORAY_ISA_SCALAR
    SSE4 = lib.CORAY_ISA_SSE4
    AVX2 = lib.CORAY_ISA_AVX2
    AVX512 = lib.CORAY_ISA_AVX512

    @property
    def config_name(self) -> str:
        """The name the config string uses ("scalar", "sse4", "avx2", "avx512")."""
        return self.name.lower()


#: The ISA names accepted by ``Device(isa=...)``; "auto" picks the widest available.
ISA_NAMES: tuple[str, ...] = ("auto", "scalar", "sse4", "avx2", "avx512")

# Bits of CORAY_DEVICE_PROPERTY_CPU_ISAS, in the C API's order.
_CPU_ISA_BITS: tuple[tuple[int, str], ...] = ((1, "scalar"), (2, "sse4"), (4, "avx2"), (8, "avx512"))

ErrorCallback = Callable[[int, str], Any]


@ffi.def_extern()
def _coray_error_trampoline(user_data: Any, status: int, message: Any) -> None:
    """The C error callback of every Device: forwards to the Python callable."""
    try:
        callback = ffi.from_handle(user_data)
        text = ffi.string(message).decode("utf-8", "replace") if message != ffi.NULL else ""
        try:
            code: int = Status(status)
        except ValueError:
            code = int(status)
        callback(code, text)
    except Exception:  # an exception must not cross into C: report it as Python would
        traceback.print_exc(file=sys.stderr)


def _release_device(ptr: Any) -> None:
    """Destructor of a Device's handle: clear the Python error callback (whose
    user_data dies with the Python object), then give the reference back."""
    lib.coray_device_set_error_callback(ptr, ffi.NULL, ffi.NULL)
    lib.coray_release(ptr)


def _config_string(config: Optional[str], isa: Optional[str | Isa], threads: Optional[int],
                   verbose: Optional[int | bool]) -> str:
    parts: list[str] = [config] if config else []
    if isa is not None:
        name = isa.config_name if isinstance(isa, Isa) else str(isa)
        parts.append(f"isa={name}")
    if threads is not None:
        if isinstance(threads, bool) or not isinstance(threads, int):
            invalid_argument(f"threads = {threads!r} is not an int")
        parts.append(f"threads={threads}")
    if verbose is not None:
        parts.append(f"verbose={int(verbose)}")
    return ",".join(parts)


class Device(Handle):
    """A coray device (``coray_device_create``): it picks the query kernels and owns
    every geometry, instance and scene made from it.

    Args:
        config: ``None`` or ``""`` for defaults, else the C config string
            (``"isa=avx2,threads=2,verbose=1"``).
        isa: one of :data:`ISA_NAMES` or an :class:`Isa`; appended as ``isa=...``.
        threads: worker threads (0 = all cores); appended as ``threads=N``.
        verbose: 0, 1 or 2: print what was chosen to stderr.

    Raises:
        InvalidArgument: an unknown key or bad value (the message names it).
        Unsupported: an ISA this CPU or build lacks.

    Use it as a context manager (``with coray.Device() as device:``) to release it
    at the end of the block; objects made from it keep the C device alive.
    """

    _C_TYPE = "CorayDevice"

    def __init__(self, config: Optional[str] = None, *, isa: Optional[str | Isa] = None,
                 threads: Optional[int] = None, verbose: Optional[int | bool] = None) -> None:
        super().__init__()
        if config is not None and not isinstance(config, str):
            invalid_argument(f"config = {config!r} is not a str")
        text = _config_string(config, isa, threads, verbose)
        out = ffi.new("CorayDevice *")
        check(lib.coray_device_create(text.encode("utf-8") if text else ffi.NULL, out))
        self._adopt(out[0], _release_device)
        self.config: str = text
        self._on_error: Optional[ErrorCallback] = None
        self._on_error_handle: Any = None  # ffi.new_handle keeping the callable reachable

    def _before_release(self) -> None:
        # The C device may outlive this object (its objects keep it); the Python
        # callable does not, so the callback is cleared first.
        if self._on_error is not None:
            lib.coray_device_set_error_callback(self._ptr, ffi.NULL, ffi.NULL)

    def _property(self, which: int) -> int:
        value = ffi.new("int64_t *")
        check(lib.coray_device_get_property(self._ptr, which, value))
        return int(value[0])

    @property
    def isa(self) -> str:
        """The ISA the device chose ("scalar", "sse4", "avx2" or "avx512")."""
        return Isa(self._property(lib.CORAY_DEVICE_PROPERTY_ISA)).config_name

    @property
    def native_width(self) -> int:
        """Lanes of the device's native packets: 1, 4, 8 or 16."""
        return self._property(lib.CORAY_DEVICE_PROPERTY_NATIVE_WIDTH)

    @property
    def threads(self) -> int:
        """Worker threads the device uses."""
        return self._property(lib.CORAY_DEVICE_PROPERTY_THREADS)

    @property
    def cpu_isas(self) -> tuple[str, ...]:
        """The instruction sets this CPU supports, narrowest first."""
        bits = self._property(lib.CORAY_DEVICE_PROPERTY_CPU_ISAS)
        return tuple(name for bit, name in _CPU_ISA_BITS if bits & bit)

    @property
    def version_number(self) -> int:
        """CORAY_DEVICE_PROPERTY_VERSION_NUMBER: the library's version number."""
        return self._property(lib.CORAY_DEVICE_PROPERTY_VERSION_NUMBER)

    @property
    def on_error(self) -> Optional[ErrorCallback]:
        """The callable receiving ``(status, message)`` for every failing call of this
        device's objects, on the thread that made the call; ``None`` for none.

        Set through coray_device_set_error_callback(). An exception it raises is
        printed to stderr (it cannot cross into C). It must not change this device's
        objects. Raises InvalidArgument when set on a released device.
        """
        return self._on_error

    @on_error.setter
    def on_error(self, callback: Optional[ErrorCallback]) -> None:
        if callback is None:
            check(lib.coray_device_set_error_callback(self._ptr, ffi.NULL, ffi.NULL))
            self._on_error, self._on_error_handle = None, None
            return
        if not callable(callback):
            invalid_argument(f"on_error = {callback!r} is not callable")
        handle = ffi.new_handle(callback)
        check(lib.coray_device_set_error_callback(self._ptr, lib._coray_error_trampoline, handle))
        # Kept alive on the Device: the C side holds only the raw user_data pointer.
        self._on_error, self._on_error_handle = callback, handle
