"""coray.errors: the status -> exception mapping and check()."""
from __future__ import annotations

import errno
import os

import pytest

import coray
from coray import errors
from coray._ffi import lib

EXPECTED = {
    lib.CORAY_ERROR_INVALID_ARGUMENT: (coray.InvalidArgument, ValueError),
    lib.CORAY_ERROR_INVALID_OPERATION: (coray.InvalidOperation, RuntimeError),
    lib.CORAY_ERROR_OUT_OF_MEMORY: (coray.OutOfMemory, MemoryError),
    lib.CORAY_ERROR_UNSUPPORTED: (coray.Unsupported, NotImplementedError),
    lib.CORAY_ERROR_IO: (coray.IOError, OSError),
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
    assert coray.IoError is coray.IOError_ is coray.IOError
    assert issubclass(coray.IOError, coray.Error) and issubclass(coray.IOError, OSError)
    error = coray.IOError("cannot open x.exr")
    assert str(error) == "cannot open x.exr" and error.status == lib.CORAY_ERROR_IO
    assert error.status_name == "CORAY_ERROR_IO"
    assert error.filename is None and error.errno is None


@pytest.mark.parametrize("cls, builtin", [
    (coray.FileNotFound, FileNotFoundError), (coray.PermissionDenied, PermissionError),
    (coray.IsADirectory, IsADirectoryError), (coray.NotADirectory, NotADirectoryError)])
def test_io_error_subclasses_are_the_builtin_ones(cls, builtin):
    assert issubclass(cls, coray.IOError) and issubclass(cls, builtin)
    assert issubclass(cls, coray.Error) and cls.default_status == lib.CORAY_ERROR_IO


def test_check_with_a_filename_tells_what_is_wrong_with_it(tmp_path):
    missing = tmp_path / "missing.json"
    with pytest.raises(FileNotFoundError) as caught:
        errors.check(lib.CORAY_ERROR_IO, filename=missing)
    error = caught.value
    assert type(error) is coray.FileNotFound and isinstance(error, coray.IOError)
    assert error.filename == str(missing) and error.errno == errno.ENOENT
    assert error.strerror == os.strerror(errno.ENOENT)
    assert error.status == lib.CORAY_ERROR_IO and error.message == errors.last_error()
    with pytest.raises(IsADirectoryError) as caught:
        errors.check(lib.CORAY_ERROR_IO, filename=str(tmp_path))
    assert caught.value.errno == errno.EISDIR and caught.value.filename == str(tmp_path)
    present = tmp_path / "present.json"
    present.write_text("{}")
    with pytest.raises(coray.IOError) as caught:  # the file is fine: something it names is not
        errors.check(lib.CORAY_ERROR_IO, filename=present)
    assert type(caught.value) is coray.IOError and caught.value.errno is None
    assert caught.value.filename == str(present)
    with pytest.raises(NotADirectoryError):
        errors.check(lib.CORAY_ERROR_IO, filename=present / "x.exr", writing=True)
    with pytest.raises(FileNotFoundError):
        errors.check(lib.CORAY_ERROR_IO, filename=tmp_path / "no" / "x.exr", writing=True)
    with pytest.raises(coray.IOError) as caught:  # a writable folder: the C side failed
        errors.check(lib.CORAY_ERROR_IO, filename=tmp_path / "x.exr", writing=True)
    assert type(caught.value) is coray.IOError
    assert errors.check(lib.CORAY_OK, filename=missing) is None


def test_an_unreadable_file_is_a_permission_error(tmp_path, monkeypatch):
    locked = tmp_path / "locked.json"
    locked.write_text("{}")
    locked.chmod(0)
    if os.geteuid() == 0:
        # root reads every file: the file system is asked as it would answer anyone else.
        real_access = os.access
        monkeypatch.setattr(os, "access", lambda path, mode, **kw: False if os.fsdecode(path) == str(locked)
                            else real_access(path, mode, **kw))
    with pytest.raises(PermissionError) as caught:
        errors.check(lib.CORAY_ERROR_IO, filename=locked)
    assert type(caught.value) is coray.PermissionDenied and caught.value.errno == errno.EACCES
    assert os.fspath(caught.value.filename) == str(locked)


def test_python_side_error_carries_default_status():
    error = coray.InvalidArgument("bad")
    assert error.status == coray.Status.ERROR_INVALID_ARGUMENT
    assert "CORAY_ERROR_INVALID_ARGUMENT" in repr(error)


def test_message_is_the_c_message():
    with pytest.raises(coray.InvalidArgument) as caught:
        coray.Device("colour=blue")
    assert "colour" in caught.value.message
    assert str(caught.value) == caught.value.message


@pytest.mark.parametrize("cls", [coray.Error, coray.InvalidArgument, coray.InvalidOperation, coray.OutOfMemory,
                                 coray.Unsupported, coray.IOError, coray.FileNotFound, coray.PermissionDenied,
                                 coray.IsADirectory, coray.ParseError, coray.Cancelled, coray.InternalError])
def test_errors_survive_pickling(cls):
    # coray.distributed sends a worker's exception to the client by pickle: the same
    # class, status, message (and IOError's filename and errno) come back.
    import errno
    import pickle
    if issubclass(cls, coray.IOError):
        error = cls("scene.json: cannot open", None, "scene.json", errno.ENOENT)
    else:
        error = cls("look_at = (0, 0, 5) equals position")
    back = pickle.loads(pickle.dumps(error))
    assert type(back) is cls
    assert (back.status, back.status_name, back.message, str(back)) == \
        (error.status, error.status_name, error.message, str(error))
    if issubclass(cls, coray.IOError):
        assert (back.filename, back.errno, back.strerror) == ("scene.json", errno.ENOENT, error.strerror)
