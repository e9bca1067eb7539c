"""coray.errors: the status -> exception mapping and check()."""
from __future__ import annotations

import pytest

import coray
from coray import errors
from coray._ffi import lib

EXPECTED = {
    lib.CORAY_ERROR_INVALID_ARGUMENT: (coray.InvalidArgument, ValueError),
    lib.CORAY_ERROR_INVALID_OPERATION: (coray.InvalidOperation, RuntimeError),
    lib.CORAY_ERROR_OUT_OF_MEMORY: (coray.OutOfMemory, MemoryError),
    lib.CORAY_ERROR_UNSUPPORTED: (coray.Unsupported, NotImplementedError),
    lib.CORAY_ERROR_IO: (coray.IOError_, OSError),
    lib.CORAY_ERROR_PARSE: (coray.ParseError, ValueError),
    lib.CORAY_ERROR_CANCELLED: (coray.Cancelled, coray.Error),
    lib.CORAY_ERROR_INTERNAL: (coray.InternalError, RuntimeError),
}


def test_check_ok_returns_none():
    assert errors.check(lib.CORAY_OK) is None


@pytest.mark.parametrize("status", sorted(EXPECTED))
def test_check_raises_the_class_of_each_status(status):
    cls, builtin = EXPECTED[status]
    with pytest.raises(cls) as caught:
        errors.check(status)
    error = caught.value
    assert isinstance(error, coray.Error) and isinstance(error, builtin)
    assert error.status == status and isinstance(error.status, coray.Status)
    assert error.status_name == coray.status_name(status)
    assert error.status_name.startswith("CORAY_ERROR_")
    assert error.message == errors.last_error()


def test_unknown_status_raises_base_error():
    with pytest.raises(coray.Error) as caught:
        errors.check(1234)
    assert type(caught.value) is coray.Error
    assert caught.value.status == 1234
    assert caught.value.status_name == "CORAY_STATUS_UNKNOWN"


def test_io_error_alias_and_os_error_fields():
    assert coray.IoError is coray.IOError_
    error = coray.IOError_("cannot open x.exr")
    assert str(error) == "cannot open x.exr" and error.status == lib.CORAY_ERROR_IO
    assert error.status_name == "CORAY_ERROR_IO"


def test_python_side_error_carries_default_status():
    error = coray.InvalidArgument("bad")
    assert error.status == coray.Status.ERROR_INVALID_ARGUMENT
    assert "CORAY_ERROR_INVALID_ARGUMENT" in repr(error)


def test_message_is_the_c_message():
    with pytest.raises(coray.InvalidArgument) as caught:
        coray.Device("colour=blue")
    assert "colour" in caught.value.message
    assert str(caught.value) == caught.value.message
