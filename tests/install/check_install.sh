#!/usr/bin/env bash
# Installs the build into a fresh prefix, then builds and runs a C99 program
# against the installed tree twice: through pkg-config and through find_package.
set -euo pipefail
build="$1"; work="$2"; src="$3"; cc="$4"
rm -rf "$work"; mkdir -p "$work"
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" >/dev/null
libdir=$(dirname "$(find "$prefix" -name 'libcoray.so' | head -1)")
test -f "$prefix/include/coray.h"
test -f "$libdir/pkgconfig/coray.pc"
test -f "$libdir/cmake/coray/corayConfig.cmake"

# pkg-config (the .pc file's prefix is the configured one; point it at this tree).
export PKG_CONFIG_PATH="$libdir/pkgconfig"
cflags=$(pkg-config --define-variable=prefix="$prefix" --cflags coray)
libs=$(pkg-config --define-variable=prefix="$prefix" --libs coray)
"$cc" -std=c99 -pedantic-errors -Wall -Wextra -Werror $cflags "$src/consumer.c" $libs -o "$work/consumer_pc" -lm
LD_LIBRARY_PATH="$libdir" "$work/consumer_pc"

# CMake package.
mkdir -p "$work/cmake_project"
cat > "$work/cmake_project/CMakeLists.txt" <<CMAKE
cmake_minimum_required(VERSION 3.16)
project(coray_consumer C)
set(CMAKE_C_STANDARD 99)
find_package(coray 0.1 REQUIRED)
add_executable(consumer "$src/consumer.c")
target_link_libraries(consumer PRIVATE coray::coray m)
CMAKE
cmake -S "$work/cmake_project" -B "$work/cmake_build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_C_COMPILER="$cc" >/dev/null
cmake --build "$work/cmake_build" >/dev/null
LD_LIBRARY_PATH="$libdir" "$work/cmake_build/consumer"
