"""The base of every handle class: ownership of one C reference through ffi.gc."""
from __future__ import annotations

from typing import Any, Callable, TypeVar

from coray._ffi import ffi, lib
from coray.errors import check

_Self = TypeVar("_Self", bound="Handle")


class Handle:
    """One owned reference to a coray handle (CorayDevice, CorayGeometry, ...).

    The reference is given back by :meth:`release`, at the end of a ``with`` block, or
    when the object is garbage collected (``ffi.gc(handle, coray_release)``).
    After release the object keeps the dead handle: the C library reports any later
    use of it as ``CORAY_ERROR_INVALID_ARGUMENT`` (raised as
    :class:`coray.InvalidArgument`, "... is not a live handle (already released
    ...)"), in every build; it never crashes.
    """

    _C_TYPE: str = "void *"

    def __init__(self) -> None:
        self._ptr: Any = ffi.NULL
        self._owned = False

    def _adopt(self, raw: Any, destructor: Callable[[Any], Any] = lib.coray_release) -> None:
        """Take ownership of the one reference a CONSTRUCTOR returned in raw."""
        self._ptr = ffi.gc(raw, destructor)
        self._owned = True

    @property
    def handle(self) -> Any:
        """The raw C handle (cdata). Borrowed: valid while this object owns it."""
        return self._ptr

    @property
    def released(self) -> bool:
        """True once :meth:`release` gave the reference back."""
        return not self._owned

    def _before_release(self) -> None:
        """Hook run just before the reference is given back."""

    def release(self) -> None:
        """coray_release(): give back this object's reference now.

        The C object lives on while other coray objects use it (a scene keeps its
        instances, an instance its geometry). Calling it again is a double release:
        the library reports it and this raises :class:`coray.InvalidArgument`.
        """
        if self._owned:
            self._before_release()
            ptr = self._ptr
            ffi.gc(ptr, None)  # detach the destructor: the reference is given back here
            self._ptr = ffi.cast(self._C_TYPE, ptr)
            self._owned = False
            check(lib.coray_release(self._ptr))
        else:
            check(lib.coray_release(self._ptr))

    def __enter__(self: _Self) -> _Self:
        return self

    def __exit__(self, *exc_info: object) -> None:
        if self._owned:
            self.release()

    def __repr__(self) -> str:
        state = "released" if not self._owned else hex(int(ffi.cast("uintptr_t", self._ptr)))
        return f"<coray.{type(self).__name__} {state}>"
