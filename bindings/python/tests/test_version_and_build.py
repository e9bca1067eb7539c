"""Version check at import, and the cdef generated from coray.h."""
from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

import coray
from coray._ffi import ffi, lib

REPO = Path(__file__).resolve().parents[3]
HEADER = REPO / "include" / "coray" / "coray.h"


def _load_build_module():
    spec = importlib.util.spec_from_file_location(
        "coray_build_ffi", Path(__file__).resolve().parents[1] / "coray" / "_build_ffi.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_version_matches_header():
    assert coray.version() == ffi.string(lib.coray_version()).decode()
    assert coray.version_number == lib.coray_version_number()
    assert coray.header_version_number == lib.CORAY_VERSION_NUMBER
    assert coray.version_number // 10000 == coray.header_version_number // 10000


class _FakeLib:
    def __init__(self, header: int, library: int) -> None:
        self.CORAY_VERSION_NUMBER = header
        self.CORAY_VERSION_STRING = ffi.new("char[]", b"header-string")
        self._library = library
        self._string = ffi.new("char[]", b"library-string")

    def coray_version_number(self) -> int:
        return self._library

    def coray_version(self):
        return self._string


@pytest.mark.parametrize("header, library", [(100, 10000), (200, 100), (10100, 100)])
def test_version_mismatch_raises_import_error_naming_both(monkeypatch, header, library):
    monkeypatch.setattr(coray, "lib", _FakeLib(header, library))
    with pytest.raises(ImportError) as caught:
        coray._check_version()
    assert str(header) in str(caught.value) and str(library) in str(caught.value)


@pytest.mark.parametrize("header, library", [(100, 100), (100, 203), (10200, 10301)])
def test_compatible_versions_pass(monkeypatch, header, library):
    monkeypatch.setattr(coray, "lib", _FakeLib(header, library))
    assert coray._check_version() == (header, library)


def test_cdef_declares_every_function_of_the_header():
    build = _load_build_module()
    text = HEADER.read_text()
    cdef, alignments = build.cdef_from_header(text)
    declared = set(re.findall(r"CORAY_API\s+[^;]*?\b(coray_\w+)\s*\(", text))
    assert declared and declared <= set(dir(lib))
    for name in declared:
        assert name in cdef
    assert alignments == {"CorayRay4": 16, "CorayHit4": 16, "CorayRay8": 32, "CorayHit8": 32,
                          "CorayRay16": 64, "CorayHit16": 64}
    assert "CORAY_ALIGN" not in cdef and "CORAY_API" not in cdef and "extern \"C\"" not in cdef


def test_cdef_generator_on_a_synthetic_header():
    build = _load_build_module()
    cdef, alignments = build.cdef_from_header('''
        /* a comment with "quotes" and // slashes */
        #define X_A 3   // trailing
        #define X_B (X_A * 2 + 0x10u)
        #define X_S "1.2.3"
        #define X_INIT {sizeof(int), 0}
        #define X_F(n) n
        #define X_W __declspec(dllexport)
        #ifdef __cplusplus
        extern "C" {
        #endif
        typedef struct X_F(8) Q { float a[2]; } Q;
        #ifdef __cplusplus
        }
        #endif
    '''.replace("X_F(8)", "CORAY_ALIGN(8)"))
    assert "#define X_A ..." in cdef and "#define X_B ..." in cdef
    assert "static const char *const X_S;" in cdef
    assert "X_INIT" not in cdef and "X_F" not in cdef and "X_W" not in cdef
    assert 'extern "C"' not in cdef and "comment" not in cdef
    assert alignments == {"Q": 8} and "...;" in cdef


def test_packet_structs_have_the_documented_alignment():
    for width, alignment in coray.scene.PACKET_ALIGNMENT.items():
        assert ffi.alignof(f"CorayRay{width}") == alignment
        assert ffi.alignof(f"CorayHit{width}") == alignment
        assert ffi.sizeof(f"CorayRay{width}") == 32 * width
        assert ffi.sizeof(f"CorayHit{width}") == 36 * width


def test_dtypes_match_the_c_structs():
    assert coray.RAY_DTYPE.itemsize == ffi.sizeof("CorayRay") == 32
    assert coray.HIT_DTYPE.itemsize == ffi.sizeof("CorayHit") == 36
    for dtype, c_type in ((coray.RAY_DTYPE, "CorayRay"), (coray.HIT_DTYPE, "CorayHit")):
        for name in dtype.names:
            assert dtype.fields[name][1] == ffi.offsetof(c_type, name)


def test_constants():
    assert coray.INVALID_ID == 0xFFFFFFFF
    assert [int(i) for i in coray.Isa] == [1, 4, 8, 16]
    assert coray.ISA_NAMES == ("auto", "scalar", "sse4", "avx2", "avx512")
    assert coray.ISA_AVX2 == 8
