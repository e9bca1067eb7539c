#!/usr/bin/env bash
# Installs, by package name, everything coray's build, tests and benches need.
# Idempotent and quick when all is present (one dpkg query, one Python import).
# Run by `make demo`, `make test` and `make bench`; safe to run by hand.
set -euo pipefail

# What building the library alone needs (`make install`, `--library`; Debian names).
APT_LIBRARY_PACKAGES=(
  cmake ninja-build pkg-config ccache g++
  libtbb-dev libopenexr-dev libstb-dev libtinyobjloader-dev libtinygltf-dev nlohmann-json3-dev
)
# Tests and the rest of the build: CMocka, Google Benchmark, clang and libclang (the
# Rust bindings' bindgen; the clang build), clang's runtimes (libFuzzer and the
# sanitizers: make fuzz, make test-clang), libabigail (the ABI check), the demo's
# optional bunny.
APT_PACKAGES=(
  "${APT_LIBRARY_PACKAGES[@]}"
  clang libclang-rt-dev libcmocka-dev libbenchmark-dev libclang-dev abigail-tools
  glmark2-data
)
# Peers measured by `make bench` only; the library never links them.
# assimp-testmodels: the Wuson of scenes/room.json (20.6 MB); povray, blender: the peers of
# bench/peers/peer_bench.py, POV-Ray 3.7 and Cycles (on a bare Debian 12 with their
# libraries: 161 packages, 158 MB to download, 589 MB installed).
# openfoam-examples: the largest real meshes Debian ships (buildings, 400k triangles;
# motorbike, 332k; 36 MB to download), for bench/build_bench.cpp.
APT_BENCH_PACKAGES=(libembree-dev assimp-testmodels povray blender openfoam-examples)
PYTHON_MODULES=(cffi numpy pytest matplotlib setuptools wheel scikit_build_core auditwheel)   # import names = pip names here
# import name:pip name where they differ: Dask distributed (coray.distributed, its
# tests on a LocalCluster and bench/distributed_bench.py) and tqdm (its progress bar).
PYTHON_MODULES_NAMED=("dask:dask[distributed]" "distributed:dask[distributed]" "tqdm:tqdm")

want_bench=1
library_only=0
for arg in "$@"; do
  case "$arg" in
    --no-bench) want_bench=0 ;;
    --library) library_only=1; want_bench=0 ;;
  esac
done

packages=("${APT_PACKAGES[@]}")
if [[ $library_only == 1 ]]; then packages=("${APT_LIBRARY_PACKAGES[@]}"); fi
if [[ $want_bench == 1 ]]; then packages+=("${APT_BENCH_PACKAGES[@]}"); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

SUDO=""
if [[ $(id -u) != 0 ]]; then SUDO="sudo"; fi

if (( ${#missing[@]} )); then
  echo "bootstrap: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [[ $library_only == 1 ]]; then
  echo "bootstrap: the library's build dependencies are present"
  exit 0
fi

# Rust toolchain for the Rust bindings: use the one on PATH, else Debian's.
if ! command -v cargo >/dev/null 2>&1; then
  echo "bootstrap: installing cargo and rustc"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends cargo rustc
fi

PYTHON=${PYTHON:-python3}
if ! command -v "$PYTHON" >/dev/null 2>&1; then
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends python3 python3-pip python3-venv
fi
missing_py=()
for m in "${PYTHON_MODULES[@]}"; do
  if ! "$PYTHON" -c "import $m" >/dev/null 2>&1; then missing_py+=("$m"); fi
done
for pair in "${PYTHON_MODULES_NAMED[@]}"; do
  m=${pair%%:*} pip_name=${pair#*:}
  if ! "$PYTHON" -c "import $m" >/dev/null 2>&1 && [[ " ${missing_py[*]-} " != *" $pip_name "* ]]; then
    missing_py+=("$pip_name")
  fi
done
if (( ${#missing_py[@]} )); then
  echo "bootstrap: pip installing ${missing_py[*]}"
  if ! "$PYTHON" -m pip --version >/dev/null 2>&1; then
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends python3-pip
  fi
  "$PYTHON" -m pip install -q "${missing_py[@]}" || \
    "$PYTHON" -m pip install -q --break-system-packages "${missing_py[@]}"
fi
echo "bootstrap: all dependencies present"
