#!/usr/bin/env bash
# Build and install the Python binding against a CMake build of coray, then run its
# pytest suite (unit tests and the conformance runner).
#
#   bindings/python/run_tests.sh [BUILD_DIR] [PYTEST_ARGS...]
#
# BUILD_DIR (default build/release, relative to the repository root) holds
# libcoray.so. The package is installed into the current Python (python3, or
# $PYTHON) with pip --no-build-isolation; if that cannot work here (e.g. no `wheel`
# for an old setuptools), the extension is built in place instead and used from the
# source tree. CORAY_CONFORMANCE_OUT is passed through to the conformance runner.
# The exit code is pytest's (2 if the build itself fails).
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
build="${1:-build/release}"
[ $# -gt 0 ] && shift
case "$build" in /*) ;; *) build="$repo/$build" ;; esac
python="${PYTHON:-python3}"

if [ ! -e "$build/libcoray.so" ]; then
  echo "run_tests.sh: no libcoray.so in $build (build the library first)" >&2
  exit 2
fi
export CORAY_LIBRARY_DIR="$build"
export CORAY_INCLUDE_DIR="${CORAY_INCLUDE_DIR:-$repo/include/c_api}"

# A stale setuptools build folder would keep the run path of another build.
rm -rf "$here/build" "$here"/coray/_coray_cffi*
if ! "$python" -m pip install --no-build-isolation --no-deps --force-reinstall -q \
     --disable-pip-version-check "$here" >"$here/.pip.log" 2>&1; then
  echo "run_tests.sh: pip install failed (see below); building in place instead" >&2
  tail -n 5 "$here/.pip.log" >&2
  (cd "$here" && "$python" setup.py -q build_ext --inplace) || exit 2
  export PYTHONPATH="$here${PYTHONPATH:+:$PYTHONPATH}"
fi
rm -f "$here/.pip.log"

cd "$here" || exit 2
exec "$python" -m pytest -q -p no:cacheprovider tests "$@"
