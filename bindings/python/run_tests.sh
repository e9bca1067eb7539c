#!/usr/bin/env bash
# Build the Python binding in place against a CMake build of coray, then run its
# pytest suite (unit tests, the conformance runner, the Ctrl-C tests).
#
#   bindings/python/run_tests.sh [BUILD_DIR] [PYTEST_ARGS...]
#
# BUILD_DIR (default build/release, relative to the repository root) holds
# libcoray.so. The development build takes seconds: cffi compiles only the extension
# coray/_coray_cffi*.so into the source tree (`coray/_build_ffi.py --inplace`), linked
# against BUILD_DIR's libcoray with BUILD_DIR as its run path, and pytest imports the
# package from the source tree (PYTHONPATH). Nothing is installed. The wheel itself
# (libcoray compiled into it) is checked by check_wheel.sh (ctest -L python).
# CORAY_INCLUDE_DIR (default: the repository's include) chooses the header;
# CORAY_CONFORMANCE_OUT is passed through to the conformance runner. The exit code is
# pytest's (2 if the build itself fails).
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
build="${1:-build/release}"
[ $# -gt 0 ] && shift
case "$build" in /*) ;; *) build="$repo/$build" ;; esac
python="${PYTHON:-python3}"
include="${CORAY_INCLUDE_DIR:-$repo/include}"

if [ ! -e "$build/libcoray.so" ]; then
  echo "run_tests.sh: no libcoray.so in $build (build the library first)" >&2
  exit 2
fi

# Each run builds the extension anew against this BUILD_DIR (its run path).
rm -f "$here"/coray/_coray_cffi*
(cd "$here" && "$python" -W ignore::FutureWarning coray/_build_ffi.py --inplace --library-dir "$build" \
   --header "$include/coray/coray.h") || exit 2
rm -f "$here"/coray/_coray_cffi.c "$here"/coray/_coray_cffi.o
export PYTHONPATH="$here${PYTHONPATH:+:$PYTHONPATH}"

cd "$here" || exit 2
exec "$python" -m pytest -q -p no:cacheprovider tests "$@"
