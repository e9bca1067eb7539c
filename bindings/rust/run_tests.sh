#!/usr/bin/env bash
# The Rust binding's checks against a CMake build of libcoray (make test runs this):
#   1. coray-sys/regenerate_bindings.sh --check: the checked-in bindings match coray.h;
#   2. the examples build, and `cargo test` passes (unit, doc, threads, rendering,
#      conformance, the static link list), `system` path with CORAY_LIB_DIR=BUILD_DIR;
#   3. `cargo package` of both crates, verified (built from the packages) in `system`
#      mode, and the packaged files the bundled build needs are there;
#   4. downstream_test.sh --system: new cargo projects depending on `coray` build, and
#      their binaries run from another folder with no variables set.
# The `bundled` path (a whole C++ build, minutes) is checked by bundled_check.sh
# (make rust-bundled-check).
#   bindings/rust/run_tests.sh [BUILD_DIR]     BUILD_DIR default: build/release
# BUILD_DIR is relative to the repository root unless absolute. CORAY_CONFORMANCE_OUT
# is passed through (record steps write $CORAY_CONFORMANCE_OUT/rust/*.bin).
# Exit status: 0 when every step passed, else 1 (each failed step is named).
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${1:-build/release}"
[[ "$build" = /* ]] || build="$root/$build"
if [[ ! -e "$build/libcoray.so" ]]; then
  echo "run_tests.sh: no libcoray.so in $build (build the library first)" >&2
  exit 2
fi
build="$(cd "$build" && pwd)"
export CORAY_LIB_DIR="$build"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$here/target}"
[[ -n "${CORAY_CONFORMANCE_OUT:-}" ]] && export CORAY_CONFORMANCE_OUT
unset CORAY_STATIC
cd "$here"
failed=()
step() {
  local name="$1"; shift
  echo "== run_tests.sh: $name"
  "$@" || failed+=("$name")
}

step "bindings up to date" coray-sys/regenerate_bindings.sh --check
# `system`: coray's default feature `bundled` would build the library from source.
# The examples must keep compiling (cargo test builds them too; this says so).
step "examples build" cargo build --workspace --no-default-features --examples --quiet --color never
step "cargo test" cargo test --workspace --no-default-features --quiet --color never -- --color never

package_check() {
  # cargo verifies `coray` against the packaged coray-sys, which it extracts into
  # CARGO_HOME/registry/src/<hash of the local registry>/coray-sys-<version> and never
  # extracts again for the same version: a copy left there by an earlier run would be
  # verified instead of this one. Those folders only ever hold our own packages.
  rm -rf "${CARGO_HOME:-$HOME/.cargo}"/registry/src/*/coray-sys-[0-9]* "${CARGO_HOME:-$HOME/.cargo}"/registry/src/*/coray-[0-9]*
  # The same holds for the local registry cargo writes under the target folder: after a
  # header change its old coray-sys made the verification of coray fail until it was
  # removed (seen twice in a row in one checkout; clean clones never have one).
  rm -rf "$CARGO_TARGET_DIR/package"
  cargo package --workspace --no-default-features --allow-dirty --quiet --color never || return 1
  local list
  list="$(cargo package -p coray-sys --list --allow-dirty --quiet --color never)" || return 1
  local f
  for f in libcoray/CMakeLists.txt libcoray/cmake/coray.pc.in libcoray/include/coray/coray.h \
           libcoray/src/capi/coray.map libcoray/src/capi/version_config.h.in src/bindings_pregenerated.rs; do
    grep -qx "$f" <<<"$list" || { echo "coray-sys package lacks $f" >&2; return 1; }
  done
  if grep -E '^libcoray/(tests|bench|bindings|scenes|docs|src/cli)/' <<<"$list" >&2; then
    echo "coray-sys package holds files the bundled build does not need (above)" >&2
    return 1
  fi
}
step "cargo package" package_check
step "downstream project" ./downstream_test.sh --system "$build"

if (( ${#failed[@]} )); then
  echo "run_tests.sh: FAILED: ${failed[*]}" >&2
  exit 1
fi
echo "run_tests.sh: all passed"
