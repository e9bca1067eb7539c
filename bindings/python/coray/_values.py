"""Conversions of Python values into the fields of coray's C descriptors.

Each helper names the field in the :class:`coray.InvalidArgument` it raises, so that a
bad value is reported as the C API reports its own checks ("diffuse = 'red' is not a
number or 3 numbers"). Range checks are left to the C library, which names the field
and the value in its message; the helpers only make sure the value has a C type.
"""
from __future__ import annotations

import enum
import os
from typing import Any, Optional, Type, TypeVar

from coray.errors import invalid_argument

_E = TypeVar("_E", bound=enum.IntEnum)

UINT32_MAX = 0xFFFFFFFF


def scalar(value: Any, name: str) -> float:
    """A float from a real number (bools are refused: they are almost always a slip)."""
    if isinstance(value, bool):
        invalid_argument(f"{name} = {value!r} is not a number")
    try:
        return float(value)
    except (TypeError, ValueError):
        invalid_argument(f"{name} = {value!r} is not a number")


def vector(value: Any, name: str, size: int = 3, *, broadcast: bool = True) -> tuple[float, ...]:
    """A tuple of size floats from size numbers or (with broadcast) one number."""
    if broadcast and not isinstance(value, (str, bytes, bool)):
        try:
            number = float(value)
        except (TypeError, ValueError):
            pass
        else:
            return (number,) * size
    what = f"a number or {size} numbers" if broadcast else f"{size} numbers"
    if isinstance(value, (str, bytes)):
        invalid_argument(f"{name} = {value!r} is not {what}")
    try:
        items = list(value)
    except TypeError:
        invalid_argument(f"{name} = {value!r} is not {what}")
    if len(items) != size:
        invalid_argument(f"{name} = {value!r} has {len(items)} components, not {size}")
    return tuple(scalar(item, f"{name}[{i}]") for i, item in enumerate(items))


def uint32(value: Any, name: str) -> int:
    """An int in 0..2^32-1 (the C field's range; the library checks the rest)."""
    if isinstance(value, bool) or not isinstance(value, int):
        try:
            import numpy as np

            if isinstance(value, np.integer):
                value = int(value)
            else:
                raise TypeError
        except TypeError:
            invalid_argument(f"{name} = {value!r} is not an int")
    if not 0 <= value <= UINT32_MAX:
        invalid_argument(f"{name} = {value} is outside 0..2^32-1")
    return int(value)


def enum_member(value: Any, enum_type: Type[_E], name: str) -> int:
    """The C value of an enumerator given as the enum member, its name (case-insensitive,
    "thin_lens" or "thin-lens") or an int. An int is passed through unchecked, so that
    the library reports a value it does not know (as it would for a C caller)."""
    if isinstance(value, enum_type):
        return int(value)
    if isinstance(value, str):
        key = value.strip().upper().replace("-", "_").replace(" ", "_")
        if key in enum_type.__members__:
            return int(enum_type.__members__[key])
        known = ", ".join(m.lower() for m in enum_type.__members__)
        invalid_argument(f"{name} = {value!r} is not a {enum_type.__name__} ({known})")
    if isinstance(value, bool) or not isinstance(value, int):
        invalid_argument(f"{name} = {value!r} is not a {enum_type.__name__}, a name or an int")
    if not -0x80000000 <= value <= UINT32_MAX:
        invalid_argument(f"{name} = {value} does not fit a C enum")
    return int(value)


def enum_or_int(value: int, enum_type: Type[_E]) -> Any:
    """The enum member for a C value, or the int for a value this binding does not know."""
    try:
        return enum_type(value)
    except ValueError:
        return int(value)


def path_bytes(path: Any, name: str = "path") -> bytes:
    """A str or os.PathLike as the bytes the C library opens (NUL-free: the C string
    would end there, naming another file)."""
    try:
        raw = os.fsencode(path)
    except TypeError:
        invalid_argument(f"{name} = {path!r} is not a str or os.PathLike")
    if b"\0" in raw:
        invalid_argument(f"{name} = {path!r} contains a NUL byte")
    return raw


def file_data(data: Any, name: Optional[str]) -> tuple[bytes, Optional[bytes]]:
    """A file's contents given as bytes-like or str (UTF-8), and an optional name for
    messages, as the C API's (data, size, name) arguments take them: (bytes, the name
    as NUL-free UTF-8 or None)."""
    if isinstance(data, str):
        raw = data.encode("utf-8")
    elif isinstance(data, (bytes, bytearray, memoryview)):
        raw = bytes(data)
    else:
        invalid_argument(f"data = {data!r} is not bytes or str")
    if name is not None and not isinstance(name, str):
        invalid_argument(f"name = {name!r} is not a str or None")
    raw_name = name.encode("utf-8") if name is not None else None
    if raw_name is not None and b"\0" in raw_name:
        invalid_argument(f"name = {name!r} contains a NUL byte")
    return raw, raw_name


def optional_handle(obj: Any, cls: type, name: str) -> Optional[Any]:
    """obj itself if it is None or a cls, else InvalidArgument naming the field."""
    if obj is not None and not isinstance(obj, cls):
        invalid_argument(f"{name} = {obj!r} is not a coray.{cls.__name__} or None")
    return obj
