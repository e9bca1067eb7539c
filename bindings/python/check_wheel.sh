#!/usr/bin/env bash
# Build the wheel of the Python binding the way a user does (PEP 517, pip's build
# isolation: scikit-build-core compiles libcoray into it), install it into a fresh
# venv on another path, and render a small scene there from another folder.
#
#   bindings/python/check_wheel.sh [--sdist] [--repair] [OUT_DIR]
#
# OUT_DIR (default build/python-dist, relative to the repository root) receives the
# wheel (and the sdist and repaired wheel). The build folder is
# bindings/python/build/<wheel tag>: a rebuild is incremental, and a build in a fresh
# clone hits ccache.
#   --sdist   also build the sdist, unpack it in a temporary folder, pip install from
#             it into another fresh venv and run the same check (compiles libcoray
#             again: minutes without ccache);
#   --repair  also run `auditwheel repair` (manylinux tag, dependencies copied into the
#             wheel), print `auditwheel show`, and run the same check on that wheel.
#             Needs auditwheel (tools/bootstrap.sh) and patchelf >= 0.14.5 on PATH
#             (`pip install patchelf`; Debian 12's 0.14.3 is too old for auditwheel).
# The venvs are made with `python3 -m venv` (or $PYTHON) and get numpy and cffi from
# the package index (pip's cache). Exit code 0 when every check passed.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
python="${PYTHON:-python3}"
want_sdist=0
want_repair=0
out=""
for arg in "$@"; do
  case "$arg" in
    --sdist) want_sdist=1 ;;
    --repair) want_repair=1 ;;
    -h|--help) sed -n '2,21p' "$0"; exit 0 ;;
    -*) echo "check_wheel.sh: unknown option $arg" >&2; exit 2 ;;
    *) out="$arg" ;;
  esac
done
out="${out:-build/python-dist}"
case "$out" in /*) ;; *) out="$repo/$out" ;; esac
mkdir -p "$out"
scratch="$(mktemp -d "${TMPDIR:-/tmp}/coray-wheel-check.XXXXXX")"
trap 'rm -rf "$scratch"' EXIT
pip_quiet=(-q --disable-pip-version-check)

say() { printf '\n== %s\n' "$*"; }

# check_install WHEEL_OR_SDIST LABEL: a fresh venv, pip install, then from another
# folder: import, package contents, run path, render, IOError.
check_install() {
  local artefact="$1" label="$2"
  local venv="$scratch/venv-$label" elsewhere="$scratch/elsewhere-$label"
  say "$label: fresh venv at $venv, pip install $(basename "$artefact")"
  "$python" -m venv "$venv"
  local start=$SECONDS
  "$venv/bin/python" -m pip install "${pip_quiet[@]}" "$artefact"
  echo "installed in $((SECONDS - start)) s"
  mkdir -p "$elsewhere"
  (cd "$elsewhere" && env -u PYTHONPATH -u CORAY_LIBRARY_DIR -u CORAY_INCLUDE_DIR -u LD_LIBRARY_PATH \
     "$venv/bin/python" - "$venv" "$repo/scenes/demo.json" <<'PY'
import os
import subprocess
import sys
from pathlib import Path

venv, demo = Path(sys.argv[1]).resolve(), Path(sys.argv[2])
import numpy as np

import coray

package = Path(coray.__file__).resolve().parent
assert venv in package.parents, f"coray imported from {package}, not from the venv {venv}"
names = sorted(p.name for p in package.iterdir())
assert "py.typed" in names, names
extension = next(package.glob("_coray_cffi*.so"))
libraries = sorted(package.glob("libcoray.so*")) + sorted(package.parent.glob("coray.libs/libcoray*"))
assert libraries, f"no libcoray in the wheel: {names}"
dynamic = subprocess.run(["readelf", "-d", str(extension)], capture_output=True, text=True).stdout
runpath = [line for line in dynamic.splitlines() if "RUNPATH" in line or "RPATH" in line]
assert runpath and "$ORIGIN" in runpath[0] and "/build" not in runpath[0], runpath
print("package:", package)
print("files:", " ".join(names))
print("extension run path:", runpath[0].split("[", 1)[1].rstrip("]"))

with coray.Device(threads=2) as device:
    plane = coray.Geometry(device)
    plane.set_vertices([[-10, -10, 0], [10, -10, 0], [10, 10, 0], [-10, 10, 0]])
    plane.set_indices([[0, 1, 2], [0, 2, 3]])
    plane.material = coray.Material(device, diffuse=0.5)
    plane.commit()
    scene = coray.Scene(device)
    scene.attach(coray.Instance(device, plane))
    scene.attach_light(coray.Light.omni(device, position=(0, 0, 5), intensity=100))
    scene.commit()
    camera = coray.Camera(device, position=(0, 0, 5), look_at=(0, 0, 0))
    fb, stats = coray.render(scene, camera, coray.Framebuffer(device, 33, 33),
                             coray.RenderSettings(samples_per_pixel=1))
    centre = float(fb.luminance()[16, 16])
    expected = 0.5 / np.pi * 100 / 25
    assert abs(centre - expected) < 1e-3 * expected, (centre, expected)
    fb.write_png("plane.png")
    assert Path("plane.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    print(f"rendered 33x33: centre {centre:.6f} cd/m^2 (expected {expected:.6f}), "
          f"{stats.primary_rays} primary rays")
    try:
        coray.load_scene("no_such_scene.json", device)
    except FileNotFoundError as error:
        assert isinstance(error, coray.IOError) and error.filename == "no_such_scene.json"
        print("missing file:", type(error).__name__, repr(error.filename))
    else:
        raise AssertionError("load_scene of a missing file did not raise")

if demo.exists():
    with coray.load_scene(demo) as loaded:
        fb, stats = loaded.render(width=64, height=48, samples_per_pixel=1)
        fb.write_exr("demo.exr")
        print(f"scenes/demo.json at 64x48: {stats.rays} rays, mean {float(fb.luminance().mean()):.4g} cd/m^2")
print("coray", coray.version(), "OK from", os.getcwd())
PY
  )
}

say "pip wheel $here -> $out"
rm -f "$out"/coray-*.whl
start=$SECONDS
CMAKE_BUILD_PARALLEL_LEVEL="${CMAKE_BUILD_PARALLEL_LEVEL:-2}" \
  "$python" -m pip wheel "${pip_quiet[@]}" --no-deps -w "$out" "$here"
wheel="$(ls "$out"/coray-*.whl)"
echo "built $(basename "$wheel") in $((SECONDS - start)) s"
"$python" -m zipfile -l "$wheel"
check_install "$wheel" wheel

if [[ $want_repair == 1 ]]; then
  say "auditwheel"
  # auditwheel repair needs patchelf >= 0.14.5 on PATH: Debian 12's is 0.14.3, the
  # one of `pip install patchelf` is recent.
  if ! "$python" -m auditwheel --version >/dev/null 2>&1 || ! command -v patchelf >/dev/null 2>&1; then
    echo "check_wheel.sh: --repair needs auditwheel and patchelf >= 0.14.5 (pip install auditwheel patchelf)" >&2
    exit 2
  fi
  echo "$(command -v patchelf): $(patchelf --version)"
  "$python" -m auditwheel show "$wheel"
  rm -rf "$out/repaired" && mkdir -p "$out/repaired"
  "$python" -m auditwheel repair -w "$out/repaired" "$wheel"
  repaired="$(ls "$out"/repaired/coray-*.whl)"
  "$python" -m auditwheel show "$repaired"
  "$python" -m zipfile -l "$repaired"
  check_install "$repaired" repaired
fi

if [[ $want_sdist == 1 ]]; then
  say "sdist"
  rm -f "$out"/coray-*.tar.gz
  # The PEP 517 hook itself (what `python -m build --sdist` calls), with the
  # scikit-build-core that tools/bootstrap.sh installs.
  (cd "$here" && "$python" -c 'import sys; from scikit_build_core.build import build_sdist; print(build_sdist(sys.argv[1]))' "$out")
  sdist="$(ls "$out"/coray-*.tar.gz)"
  tar -tzf "$sdist" | sed -n '1,400p' | grep -E '/(pyproject.toml|CMakeLists.txt|native/CMakeLists.txt|native/include/coray/coray.h|coray/py.typed|LICENSE-MIT)$'
  mkdir -p "$scratch/unpacked"
  tar -xzf "$sdist" -C "$scratch/unpacked"
  start=$SECONDS
  CMAKE_BUILD_PARALLEL_LEVEL="${CMAKE_BUILD_PARALLEL_LEVEL:-2}" check_install "$(ls -d "$scratch"/unpacked/coray-*)" sdist
  echo "sdist built, installed and checked in $((SECONDS - start)) s"
fi
say "check_wheel.sh: all checks passed"
