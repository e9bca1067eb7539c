#!/usr/bin/env bash
# Installs the build into a fresh prefix, moves the tree (coray.pc and the CMake
# package must find their prefix from where they are), then builds the C examples
# (strict C99, warnings as errors) against it twice, through pkg-config (examples/c/Makefile) and
# through find_package (examples/c/CMakeLists.txt), and runs them from another folder
# with no environment variables: first_program traces a packet, render_scene loads,
# renders and writes a bundled scene.
#   check_install.sh BUILD_DIR WORK_DIR C_COMPILER REPO
set -euo pipefail
build="$1"; work="$2"; cc="$3"; repo="$4"
rm -rf "$work"; mkdir -p "$work"
cmake --install "$build" --prefix "$work/staged" >/dev/null
mv "$work/staged" "$work/prefix"   # relocated: nothing may remember the staged path
prefix="$work/prefix"
libdir=$(dirname "$(find "$prefix" -name 'libcoray.so' | head -1)")
doc="$prefix/share/doc/coray"
for f in "$prefix/include/coray/coray.h" "$libdir/pkgconfig/coray.pc" "$libdir/cmake/coray/corayConfig.cmake" \
         "$doc/README.md" "$doc/LICENSE-MIT" "$doc/LICENSE-APACHE" "$doc/docs/c_api.md" \
         "$doc/examples/c/first_program.c" "$doc/examples/c/render_scene.c" \
         "$doc/examples/c/CMakeLists.txt" "$doc/examples/c/Makefile"; do
  test -f "$f" || { echo "missing from the installed tree: ${f#$prefix/}"; exit 1; }
done
if grep -rq "$work/staged" "$libdir/pkgconfig" "$libdir/cmake"; then
  echo "the installed package files name the staging prefix"; exit 1
fi

run_examples() {  # $1: folder with first_program and render_scene
  (cd "$work" && env -u LD_LIBRARY_PATH "$1/first_program" | grep -c 't = 2, triangle 0' | grep -qx 4)
  (cd "$work" && env -u LD_LIBRARY_PATH "$1/render_scene" "$repo/scenes/demo.json" "$1/demo.exr" "$1/demo.png" 64 48)
  test -s "$1/demo.exr" && test -s "$1/demo.png"
}

# pkg-config, no --define-variable: the .pc file finds its own prefix.
export PKG_CONFIG_PATH="$libdir/pkgconfig"
test "$(pkg-config --variable=includedir coray)" -ef "$prefix/include"
cp -r "$doc/examples/c" "$work/examples_pc"
make -s -C "$work/examples_pc" CC="$cc" CFLAGS="-O2 -Werror -pedantic-errors" >/dev/null
run_examples "$work/examples_pc"
unset PKG_CONFIG_PATH

# CMake package.
cmake -S "$doc/examples/c" -B "$work/examples_cmake" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_C_COMPILER="$cc" \
  -DCMAKE_C_FLAGS="-Wall -Wextra -Werror -pedantic-errors" >/dev/null
cmake --build "$work/examples_cmake" >/dev/null
run_examples "$work/examples_cmake"
echo "installed tree: headers, library, pkg-config and CMake packages, docs and examples all work"
