# The wheel of the Python binding, driven by scikit-build-core (pyproject.toml):
#
#   1. libcoray is compiled from the coray CMake project: the repository root
#      (../..), or native/ in an sdist, which carries a copy of its CMakeLists.txt,
#      src/, include/ and cmake/. Tests, benches and the program are off
#      (pyproject.toml's cmake.define), and only what the extension links is built.
#   2. cffi emits the C source of coray._coray_cffi from coray/_build_ffi.py (the cdef
#      generated from coray.h), and CMake compiles it against that libcoray.
#   3. Component "python" installs libcoray.so.0 and the extension into the package
#      folder; the extension's run path is $ORIGIN, so the wheel runs from any path.
cmake_minimum_required(VERSION 3.22)
project(coray_python LANGUAGES C CXX)

if(NOT SKBUILD)
  message(WARNING "bindings/python/CMakeLists.txt is meant to be run by pip (scikit-build-core): "
                  "python3 -m pip install ./bindings/python")
endif()

find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/native/CMakeLists.txt)
  set(CORAY_NATIVE_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/native)
else()
  get_filename_component(CORAY_NATIVE_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
endif()
if(NOT EXISTS ${CORAY_NATIVE_SOURCE_DIR}/include/coray/coray.h)
  message(FATAL_ERROR "coray's C++ sources are not at ${CORAY_NATIVE_SOURCE_DIR} "
                      "(build from the repository, or from an sdist made by `python -m build --sdist`)")
endif()
message(STATUS "coray C++ project: ${CORAY_NATIVE_SOURCE_DIR}")

# EXCLUDE_FROM_ALL: only the targets the extension needs (libcoray) are built.
add_subdirectory(${CORAY_NATIVE_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/native EXCLUDE_FROM_ALL)

# ccache: the root CMakeLists.txt takes its own folder as CCACHE_BASEDIR. In an sdist the
# build folder is beside native/, not in it, so the base is this folder there: every
# path of a compile command is then relative, and a rebuild from an sdist unpacked in
# another (random) temporary folder hits the cache.
if(CCACHE_PROGRAM AND TARGET coray_objects)
  if(CORAY_NATIVE_SOURCE_DIR STREQUAL "${CMAKE_CURRENT_SOURCE_DIR}/native")
    set(CORAY_CCACHE_BASEDIR ${CMAKE_CURRENT_SOURCE_DIR})
  else()
    set(CORAY_CCACHE_BASEDIR ${CORAY_NATIVE_SOURCE_DIR})
  endif()
  set(CORAY_PYTHON_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${CORAY_CCACHE_BASEDIR} CCACHE_NOHASHDIR=1
      ${CCACHE_PROGRAM})
  foreach(target coray_objects coray_kernels_scalar coray_kernels_sse4 coray_kernels_avx2 coray_kernels_avx512)
    if(TARGET ${target})
      set_target_properties(${target} PROPERTIES C_COMPILER_LAUNCHER "${CORAY_PYTHON_LAUNCHER}"
                                                 CXX_COMPILER_LAUNCHER "${CORAY_PYTHON_LAUNCHER}")
    endif()
  endforeach()
  set(CMAKE_C_COMPILER_LAUNCHER ${CORAY_PYTHON_LAUNCHER})
endif()

# One file, libcoray.so.0 (the SONAME), rather than the .so.0.1.0 file plus symlinks
# that a wheel cannot hold.
get_target_property(CORAY_SOVERSION coray SOVERSION)
set_target_properties(coray PROPERTIES VERSION ${CORAY_SOVERSION})

set(CORAY_HEADER ${CORAY_NATIVE_SOURCE_DIR}/include/coray/coray.h)
set(CORAY_CFFI_SOURCE ${CMAKE_CURRENT_BINARY_DIR}/_coray_cffi.c)
add_custom_command(
  OUTPUT ${CORAY_CFFI_SOURCE}
  COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/coray/_build_ffi.py
          --emit-c ${CORAY_CFFI_SOURCE} --header ${CORAY_HEADER}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/coray/_build_ffi.py ${CORAY_HEADER}
  COMMENT "cffi: emitting the C source of coray._coray_cffi"
  VERBATIM)

python_add_library(_coray_cffi MODULE WITH_SOABI ${CORAY_CFFI_SOURCE})
target_link_libraries(_coray_cffi PRIVATE coray)
set_target_properties(_coray_cffi PROPERTIES INSTALL_RPATH "$ORIGIN")

install(TARGETS _coray_cffi LIBRARY DESTINATION coray COMPONENT python)
install(TARGETS coray LIBRARY DESTINATION coray COMPONENT python NAMELINK_SKIP)
