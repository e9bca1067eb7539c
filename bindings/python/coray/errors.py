"""Exceptions of coray, one per CorayStatus, and :func:`check`.

Every fallible C call returns a ``CorayStatus``; :func:`check` turns a non-OK status
into an exception carrying the status, its enumerator name and the calling thread's
``coray_last_error()`` message. Each class is also a fitting builtin exception, so
``except ValueError`` catches a bad argument as Python code expects.
"""
from __future__ import annotations

import enum
import errno
import os
import stat
from typing import Any, ClassVar, NoReturn

from coray._ffi import ffi, lib


class Status(enum.IntEnum):
    """The CorayStatus values (fixed by the C API; new ones may be added)."""

    OK = lib.CORAY_OK
    ERROR_INVALID_ARGUMENT = lib.CORAY_ERROR_INVALID_ARGUMENT
    ERROR_INVALID_OPERATION = lib.CORAY_ERROR_INVALID_OPERATION
    ERROR_OUT_OF_MEMORY = lib.CORAY_ERROR_OUT_OF_MEMORY
    ERROR_UNSUPPORTED = lib.CORAY_ERROR_UNSUPPORTED
    ERROR_IO = lib.CORAY_ERROR_IO
    ERROR_PARSE = lib.CORAY_ERROR_PARSE
    ERROR_CANCELLED = lib.CORAY_ERROR_CANCELLED
    ERROR_INTERNAL = lib.CORAY_ERROR_INTERNAL


def status_name(status: int) -> str:
    """The enumerator name of a status as coray_status_name() gives it
    ("CORAY_ERROR_PARSE"; "CORAY_STATUS_UNKNOWN" for an unknown value)."""
    return ffi.string(lib.coray_status_name(int(status))).decode("ascii", "replace")


def last_error() -> str:
    """coray_last_error(): the calling thread's message of its last failing call."""
    return ffi.string(lib.coray_last_error()).decode("utf-8", "replace")


class Error(Exception):
    """Base of every coray error.

    Attributes:
        status: the CorayStatus (a :class:`Status` member where the value is known).
        status_name: the enumerator name, e.g. ``"CORAY_ERROR_PARSE"``.
        message: the message (for C failures, ``coray_last_error()``).
    """

    default_status: ClassVar[int] = -1

    def __init__(self, message: str = "", status: int | None = None) -> None:
        super().__init__(message)
        code = self.default_status if status is None else int(status)
        try:
            self.status: int = Status(code)
        except ValueError:
            self.status = code
        self.status_name: str = status_name(code) if code >= 0 else "CORAY_STATUS_UNKNOWN"
        self.message: str = message

    def __str__(self) -> str:
        return self.message

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.status_name}: {self.message!r})"

    def __reduce__(self) -> tuple[Any, ...]:
        # Pickled (e.g. by Dask, from a worker to the client) as class, message and
        # status, with the attributes (IOError's filename, errno): the same exception
        # comes back, never a pickling error in its place.
        state = dict(self.__dict__)
        if isinstance(self, OSError):  # OSError keeps these outside __dict__
            state.update(filename=self.filename, errno=self.errno, strerror=self.strerror)
        return (_rebuild_error, (type(self), self.message, int(self.status)), state)


def _rebuild_error(cls: type, message: str, status: int) -> "Error":
    """The unpickling half of :meth:`Error.__reduce__`."""
    return cls(message, status)


class InvalidArgument(Error, ValueError):
    """CORAY_ERROR_INVALID_ARGUMENT: a NULL, dead or wrong-type handle, a bad value."""

    default_status = lib.CORAY_ERROR_INVALID_ARGUMENT


class InvalidOperation(Error, RuntimeError):
    """CORAY_ERROR_INVALID_OPERATION: right arguments, wrong state (query before commit)."""

    default_status = lib.CORAY_ERROR_INVALID_OPERATION


class OutOfMemory(Error, MemoryError):
    """CORAY_ERROR_OUT_OF_MEMORY."""

    default_status = lib.CORAY_ERROR_OUT_OF_MEMORY


class Unsupported(Error, NotImplementedError):
    """CORAY_ERROR_UNSUPPORTED: e.g. an ISA this CPU or build lacks."""

    default_status = lib.CORAY_ERROR_UNSUPPORTED


class IOError(Error, OSError):  # noqa: A001 - coray.IOError, as the C status says
    """CORAY_ERROR_IO: a file cannot be opened, read or written (also exported as
    ``coray.IOError_`` and ``coray.IoError``).

    Also an :class:`OSError`: ``filename`` is the path the call was given, ``errno``
    and ``strerror`` say what is wrong with it where that can be told from the file
    system (``ENOENT``, ``EACCES``, ``EISDIR``, ``ENOTDIR``; None otherwise, e.g. when
    the file named is there but a file it refers to is not, or its bytes are bad).
    A missing file (or a missing folder to write into) raises :class:`FileNotFound`,
    which is also a :class:`FileNotFoundError`; an unreadable or unwritable one
    :class:`PermissionDenied` (a :class:`PermissionError`), a folder given for a file
    :class:`IsADirectory` (an :class:`IsADirectoryError`).
    """

    default_status = lib.CORAY_ERROR_IO

    def __init__(self, message: str = "", status: int | None = None, filename: Any = None,
                 errno_value: int | None = None) -> None:
        super().__init__(message, status)
        self.filename = filename
        self.errno = errno_value
        self.strerror = os.strerror(errno_value) if errno_value is not None else None


class FileNotFound(IOError, FileNotFoundError):
    """CORAY_ERROR_IO for a file (or the folder to write a file into) that does not
    exist: ``errno`` is ``ENOENT``."""


class PermissionDenied(IOError, PermissionError):
    """CORAY_ERROR_IO for a file that cannot be read (or written): ``errno`` is
    ``EACCES``."""


class IsADirectory(IOError, IsADirectoryError):
    """CORAY_ERROR_IO for a folder given where a file was expected: ``errno`` is
    ``EISDIR``."""


class NotADirectory(IOError, NotADirectoryError):
    """CORAY_ERROR_IO for a path through something that is not a folder: ``errno`` is
    ``ENOTDIR``."""


IOError_ = IOError
IoError = IOError

_IO_BY_ERRNO: dict[int, type[IOError]] = {
    errno.ENOENT: FileNotFound, errno.EACCES: PermissionDenied, errno.EPERM: PermissionDenied,
    errno.EISDIR: IsADirectory, errno.ENOTDIR: NotADirectory,
}


def _path_errno(path: Any, writing: bool) -> int | None:
    """What the file system says is wrong with path for reading (or writing), or
    None when nothing is (the file is there and readable)."""
    try:
        name = os.fsdecode(path)
    except TypeError:
        return None
    try:
        info = os.stat(name)
    except OSError as error:
        if error.errno == errno.ENOENT and writing:
            parent = os.path.dirname(os.path.abspath(name))
            return errno.ENOENT if not os.path.isdir(parent) else (
                None if os.access(parent, os.W_OK) else errno.EACCES)
        return error.errno
    if stat.S_ISDIR(info.st_mode):
        return errno.EISDIR
    if not os.access(name, os.W_OK if writing else os.R_OK):
        return errno.EACCES
    return None


def io_error(message: str, filename: Any, writing: bool = False,
             status: int | None = None) -> IOError:
    """The :class:`IOError` (or its errno subclass) for a failed read of filename
    (or write, if writing), its ``filename`` the path as given (str or bytes)."""
    code = _path_errno(filename, writing)
    cls = _IO_BY_ERRNO.get(code, IOError) if code is not None else IOError
    if isinstance(filename, os.PathLike):
        filename = os.fspath(filename)
    return cls(message, status, filename=filename, errno_value=code)


class ParseError(Error, ValueError):
    """CORAY_ERROR_PARSE."""

    default_status = lib.CORAY_ERROR_PARSE


class Cancelled(Error):
    """CORAY_ERROR_CANCELLED: a progress callback asked to stop (also exported as
    ``coray.CancelledError``)."""

    default_status = lib.CORAY_ERROR_CANCELLED


CancelledError = Cancelled


class InternalError(Error, RuntimeError):
    """CORAY_ERROR_INTERNAL: a bug in coray; please report it."""

    default_status = lib.CORAY_ERROR_INTERNAL


_BY_STATUS: dict[int, type[Error]] = {
    cls.default_status: cls
    for cls in (InvalidArgument, InvalidOperation, OutOfMemory, Unsupported, IOError,
                ParseError, Cancelled, InternalError)
}


def error_for(status: int, message: str, filename: Any = None, writing: bool = False) -> Error:
    """The exception for a non-OK status (base :class:`Error` for an unknown one). For
    CORAY_ERROR_IO with the path the call was given, an :class:`IOError` subclass
    that says what is wrong with that path (see :func:`io_error`)."""
    if int(status) == lib.CORAY_ERROR_IO and filename is not None:
        return io_error(message, filename, writing, status)
    return _BY_STATUS.get(int(status), Error)(message, status)


def check(status: int, filename: Any = None, writing: bool = False) -> None:
    """Return if status is CORAY_OK, else raise its :class:`Error` subclass with the
    calling thread's coray_last_error() message. filename: the path a call that reads
    (or, if writing, writes) a file was given, for :class:`IOError`."""
    if status != 0:
        raise error_for(status, last_error(), filename, writing)


def invalid_argument(message: str) -> NoReturn:
    """Raise :class:`InvalidArgument` for a bad argument found on the Python side."""
    raise InvalidArgument(message)
