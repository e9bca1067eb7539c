"""Build script of the cffi extension ``coray._coray_cffi`` (API, out-of-line mode).

The cdef is generated from ``coray.h`` itself at build time, so the declarations the
binding sees can never drift from the header:

* comments are removed (string literals are respected);
* preprocessor directives are dropped, and the contents of ``#if``/``#ifdef``
  blocks that test ``__cplusplus`` (the ``extern "C" {`` wrapper) are skipped;
* object-like ``#define`` constants become cdef constants: integer expressions as
  ``#define NAME ...`` (cffi asks the C compiler for the value), string literals as
  ``static const char *const NAME;``, float literals as ``static const float NAME;``; brace initialisers (``*_INIT``) and
  function-like or empty macros (``CORAY_API``, ``CORAY_ALIGN(n)``) are left out;
* ``CORAY_API`` is removed, and a struct declared ``struct CORAY_ALIGN(n) Name {...}``
  loses the attribute and gets a trailing ``...;`` so that cffi takes its size and
  alignment (16/32/64 bytes for the packets) from the C compiler instead of
  computing a 4-byte alignment from the fields.

Two uses:

* the wheel build (``CMakeLists.txt``, run by pip through scikit-build-core) calls
  ``python coray/_build_ffi.py --emit-c OUT.c --header coray.h``: cffi writes the C
  source of the extension, which CMake compiles and links against the libcoray it
  built;
* the development build of the test suite (``run_tests.sh``) calls
  ``python coray/_build_ffi.py --inplace --library-dir build/release``: cffi compiles
  ``coray/_coray_cffi*.so`` in the source tree, linked against that libcoray with its
  folder as run path.

``--header`` defaults to ``$CORAY_INCLUDE_DIR/coray/coray.h`` (else the repository's
``include/coray/coray.h``), ``--library-dir`` to ``$CORAY_LIBRARY_DIR`` (else the
repository's ``build/release``).
"""
from __future__ import annotations

import os
import re
from pathlib import Path

from cffi import FFI

_HERE = Path(__file__).resolve().parent
_REPO = _HERE.parents[2]  # bindings/python/coray -> repository root


def include_dir() -> Path:
    """The folder of coray.h: $CORAY_INCLUDE_DIR or <repo>/include (the folder holding coray/coray.h)."""
    return Path(os.environ.get("CORAY_INCLUDE_DIR") or _REPO / "include").resolve()


def library_dir() -> Path:
    """The folder of libcoray: $CORAY_LIBRARY_DIR or <repo>/build/release."""
    return Path(os.environ.get("CORAY_LIBRARY_DIR") or _REPO / "build" / "release").resolve()


def _strip_comments(text: str) -> str:
    """Remove /* */ and // comments, leaving string and char literals intact."""
    out: list[str] = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(text[i : j + 1])
            i = j + 1
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            if j < 0:
                raise ValueError("unterminated comment in coray.h")
            out.append(" " if "\n" not in text[i:j] else "\n" * text.count("\n", i, j))
            i = j + 2
        elif text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        else:
            out.append(c)
            i += 1
    return "".join(out)


_FLOAT_LITERAL = re.compile(r"[0-9]+\.[0-9]*(?:[eE][+-]?[0-9]+)?[fF]?")
_DEFINE = re.compile(r"#\s*define\s+(\w+)(\(?)\s*(.*)$")
_INTEGER_EXPR = re.compile(r"^[\w\s()+\-*/|&~<>^]+$")
_NUMBER = re.compile(r"^(0[xX][0-9a-fA-F]+|\d+)[uUlL]*$")


def _is_integer_expression(value: str, known: set[str]) -> bool:
    """Whether value is built only from integer literals, operators, parentheses and
    the names of integer constants defined before it."""
    if not _INTEGER_EXPR.match(value):
        return False
    words = re.findall(r"\w+", value)
    return all(_NUMBER.match(word) or word in known for word in words)


def _constant_decl(name: str, function_like: str, value: str, known: set[str]) -> str | None:
    """The cdef line for one #define, or None when it is not a constant."""
    value = value.strip()
    if function_like or not value or name.endswith("_H"):
        return None
    if value.startswith('"'):
        return f"static const char *const {name};"
    if "{" in value:
        return None  # *_INIT brace initialisers: the binding fills struct_size itself
    if _is_integer_expression(value, known):
        known.add(name)
        return f"#define {name} ..."
    if _FLOAT_LITERAL.fullmatch(value):
        return f"static const float {name};"  # e.g. CORAY_MAX_COORDINATE
    return None


def cdef_from_header(text: str) -> tuple[str, dict[str, int]]:
    """Turn coray.h into cffi cdef source.

    Returns (cdef, alignments) where alignments maps each struct declared with
    CORAY_ALIGN(n) to n (the binding verifies them against ffi.alignof at import).
    """
    text = _strip_comments(text).replace("\\\n", " ")
    body: list[str] = []
    constants: list[str] = []
    integer_constants: set[str] = set()
    # One entry per open #if: whether it tests __cplusplus, and whether its current
    # branch is skipped. Only __cplusplus blocks (the extern "C" wrapper) are skipped.
    blocks: list[list[bool]] = []
    for line in text.splitlines():
        stripped = line.strip()
        skipping = [block[1] for block in blocks]
        if stripped.startswith("#"):
            directive = stripped[1:].strip()
            keyword = directive.split(None, 1)[0] if directive else ""
            if keyword in ("if", "ifdef", "ifndef"):
                cplusplus = "__cplusplus" in directive
                blocks.append([cplusplus, cplusplus and keyword != "ifndef"])
            elif keyword in ("else", "elif"):
                if blocks and blocks[-1][0]:
                    blocks[-1][1] = not blocks[-1][1]
            elif keyword == "endif":
                if blocks:
                    blocks.pop()
            elif keyword == "define" and not any(skipping):
                match = _DEFINE.match(stripped)
                if match:
                    decl = _constant_decl(*match.groups(), known=integer_constants)
                    if decl and decl not in constants:
                        constants.append(decl)
            continue
        if any(skipping):
            continue
        body.append(line)
    source = "\n".join(body)
    source = re.sub(r"\bCORAY_API\b", "", source)

    alignments: dict[str, int] = {}

    def unalign(match: re.Match[str]) -> str:
        alignments[match.group(2)] = int(match.group(1))
        return f"struct {match.group(2)} {{{match.group(3)}    ...;\n}}"

    source = re.sub(r"struct\s+CORAY_ALIGN\((\d+)\)\s+(\w+)\s*\{([^}]*)\}", unalign, source)
    if "CORAY_ALIGN" in source:
        raise ValueError("coray.h uses CORAY_ALIGN in a form this build script does not know")
    source = re.sub(r"\n\s*\n+", "\n", source).strip()
    return "\n".join(constants) + "\n" + source + "\n", alignments


# The trampolines through which C calls back into Python: every device error
# callback, and the progress callback of coray_render().
_EXTERN_PYTHON = """
extern "Python" void _coray_error_trampoline(void *user_data, CorayStatus status,
                                             const char *message);
extern "Python" int _coray_progress_trampoline(void *user_data, float fraction);
"""


def make_ffibuilder(header: Path | None = None, library: Path | None = None) -> FFI:
    """An FFI builder for coray._coray_cffi from coray.h (header, default
    include_dir()/coray/coray.h), linked against the libcoray in library (default
    library_dir()), which is also its run path."""
    header = (header or include_dir() / "coray" / "coray.h").resolve()
    cdef, _ = cdef_from_header(header.read_text(encoding="utf-8"))
    builder = FFI()
    builder.cdef(cdef + _EXTERN_PYTHON)
    libdir = str((library or library_dir()).resolve())
    builder.set_source(
        "coray._coray_cffi",
        '#include "coray/coray.h"',
        include_dirs=[str(header.parents[1])],
        library_dirs=[libdir],
        libraries=["coray"],
        runtime_library_dirs=[libdir],
    )
    return builder


def main(argv: list[str] | None = None) -> int:
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    mode = parser.add_mutually_exclusive_group(required=True)
    mode.add_argument("--emit-c", type=Path, metavar="OUT.c",
                      help="write the C source of the extension (the wheel build)")
    mode.add_argument("--inplace", action="store_true",
                      help="compile coray/_coray_cffi*.so in the source tree (development)")
    parser.add_argument("--header", type=Path, help="coray.h (default: %(default)s)",
                        default=include_dir() / "coray" / "coray.h")
    parser.add_argument("--library-dir", type=Path, default=library_dir(),
                        help="the folder of libcoray.so for --inplace (default: %(default)s)")
    args = parser.parse_args(argv)
    builder = make_ffibuilder(args.header, args.library_dir)
    if args.emit_c:
        builder.emit_c_code(str(args.emit_c))
    else:
        if not any(args.library_dir.glob("libcoray.so*")):
            parser.error(f"no libcoray.so in {args.library_dir} (build the library first)")
        builder.compile(tmpdir=str(_HERE.parent), verbose=False)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
