#!/usr/bin/env bash
# A new cargo project that depends on `coray` by path, as README.md says, is built with
# `cargo build`; its binary is then run from another folder with no LD_LIBRARY_PATH
# (nor any other variable of ours) and must trace and render a triangle.
#
#   downstream_test.sh --system [BUILD_DIR]   run_tests.sh (make test); seconds
#   downstream_test.sh --bundled              bundled_check.sh (make rust-bundled-check);
#                                             builds libcoray from source: minutes
#
# --bundled: the README's recipe exactly (`cargo add coray --path ...`, default
#   features = `bundled`): libcoray.a built from coray-sys's packaged sources.
# --system: `coray` with default-features = false, features = ["system"], twice:
#   1. CORAY_STATIC=1 with CORAY_LIB_DIR holding a libcoray.a: BUILD_DIR's
#      libcoray_internal.a under that name (the same archive of the same objects as
#      CMake's coray_static target, which the release preset does not build);
#   2. libcoray.so found by pkg-config (BUILD_DIR/coray-uninstalled.pc), the binary's
#      rpath added by its own build.rs from DEP_CORAY_LIB_DIR (README: "a shared
#      libcoray outside the loader's paths"), the only way cargo lets a -sys crate's
#      library directory reach another package's binaries.
# BUILD_DIR (default build/release) is relative to the repository root unless absolute.
# The projects live in a fresh folder under ${TMPDIR:-/tmp}, removed on success.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
mode="${1:-}"
case "$mode" in
  --system|--bundled) ;;
  *) echo "usage: downstream_test.sh --system [BUILD_DIR] | --bundled" >&2; exit 2 ;;
esac
work="$(mktemp -d "${TMPDIR:-/tmp}/coray-downstream.XXXXXX")"
# Our variables must not leak into the projects' builds or runs.
unset CARGO_TARGET_DIR CORAY_LIB_DIR CORAY_STATIC CORAY_INCLUDE_DIR LD_LIBRARY_PATH PKG_CONFIG_PATH

main_rs='use coray::{Aovs, Camera, CameraDesc, Device, Framebuffer, Geometry, Instance, Ray, RenderSettings, Scene};

fn main() -> Result<(), coray::Error> {
    let device = Device::with_defaults()?;
    let mut mesh = Geometry::new(&device)?;
    mesh.set_vertices(&[[-1.0, -1.0, 5.0], [1.0, -1.0, 5.0], [0.0, 1.0, 5.0]])?;
    mesh.set_indices(&[[0, 1, 2]])?;
    mesh.commit()?;
    let mut scene = Scene::new(&device)?;
    scene.attach(&Instance::new(&device, &mesh)?)?;
    scene.commit()?;
    let hit = scene.intersect(&Ray::new([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]))?;
    println!("coray {} ({:?}): hit t = {}", coray::version(), device.isa()?, hit.t);
    let camera = Camera::new(&device, &CameraDesc::looking_at([0.0, 0.0, 0.0], [0.0, 0.0, 1.0]))?;
    let mut framebuffer = Framebuffer::new(&device, 16, 12, Aovs::DEPTH)?;
    let stats = coray::render(&scene, &camera, &mut framebuffer, &RenderSettings::default(), None)?;
    println!("rendered 16x12: {} primary rays, depth {} at the centre", stats.primary_rays, framebuffer.depth()?.get(8, 6));
    Ok(())
}
'

# new_project NAME: `cargo new`, then main.rs above.
new_project() {
  (cd "$work" && cargo new --quiet --vcs none "$1")
  printf '%s' "$main_rs" > "$work/$1/src/main.rs"
}

# build_and_run NAME [VAR=VALUE...]: `cargo build` with those variables, then the
# binary, run from another folder with a bare environment.
build_and_run() {
  local name="$1"; shift
  echo "== $name: cargo build $*"
  local started=$SECONDS
  (cd "$work/$name" && env "$@" cargo build --color never)
  echo "== $name: built in $((SECONDS - started)) s; running target/debug/$name from /"
  local out
  out="$(cd / && env -i HOME="$HOME" "$work/$name/target/debug/$name")"
  echo "$out"
  grep -q 'hit t = 5$' <<<"$out" || { echo "$name: wrong hit" >&2; exit 1; }
  grep -Eq 'rendered 16x12: 192 primary rays, depth 5\.0[0-9]* at the centre' <<<"$out" \
    || { echo "$name: wrong render" >&2; exit 1; }
}

if [[ "$mode" == --bundled ]]; then
  new_project app-bundled
  (cd "$work/app-bundled" && cargo add --quiet coray --path "$here/coray")
  build_and_run app-bundled
  readelf -d "$work/app-bundled/target/debug/app-bundled" | grep -q 'libcoray' \
    && { echo "app-bundled: linked libcoray dynamically" >&2; exit 1; }
else
  build="${2:-build/release}"
  [[ "$build" = /* ]] || build="$root/$build"
  build="$(cd "$build" && pwd)"
  for f in libcoray.so libcoray_internal.a coray-uninstalled.pc; do
    [[ -e "$build/$f" ]] || { echo "downstream_test.sh: no $f in $build" >&2; exit 2; }
  done

  new_project app-static
  (cd "$work/app-static" && cargo add --quiet coray --path "$here/coray" --no-default-features --features system)
  mkdir -p "$work/lib"
  cp "$build/libcoray_internal.a" "$work/lib/libcoray.a"
  build_and_run app-static CORAY_LIB_DIR="$work/lib" CORAY_STATIC=1
  readelf -d "$work/app-static/target/debug/app-static" | grep -q 'libcoray' \
    && { echo "app-static: linked libcoray dynamically" >&2; exit 1; }

  new_project app-shared
  (cd "$work/app-shared" \
    && cargo add --quiet coray --path "$here/coray" --no-default-features --features system \
    && cargo add --quiet coray-sys --path "$here/coray-sys")
  cat > "$work/app-shared/build.rs" <<'EOF'
fn main() {
    // coray-sys (a build-dependency here only for its `links` metadata) names the
    // directory of the libcoray.so it linked; the binary finds it there at run time.
    if let Ok(dir) = std::env::var("DEP_CORAY_LIB_DIR") {
        println!("cargo:rustc-link-arg=-Wl,-rpath,{dir}");
    }
}
EOF
  build_and_run app-shared PKG_CONFIG_PATH="$build"
  readelf -d "$work/app-shared/target/debug/app-shared" | grep -q "R.*PATH.*$build" \
    || { echo "app-shared: no rpath to $build" >&2; exit 1; }
fi
rm -rf "$work"
echo "downstream_test.sh $mode: passed"
