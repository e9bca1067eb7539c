cmake_minimum_required(VERSION 3.22)
project(coray VERSION 0.1.0 LANGUAGES C CXX)

# ---------------------------------------------------------------------------
# Options
option(CORAY_BUILD_STATIC "Also build a static libcoray.a" OFF)
option(CORAY_BUILD_TESTS "Build the CMocka test suites" ON)
option(CORAY_BUILD_BENCH "Build the benchmark programs" ON)
option(CORAY_BUILD_CLI "Build the coray program" ON)
option(CORAY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CORAY_UNITY "Unity build of the library sources" OFF)
option(CORAY_TSAN "Build with ThreadSanitizer (devices default to threads=1: oneTBB is not instrumented)" OFF)
option(CORAY_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; with CORAY_SANITIZE for ASan+UBSan)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_C_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  # Paths relative to the source tree, and the build folder left out of the hash, so
  # that clones in different folders (CI's fresh clones) share cache entries.
  set(CORAY_CCACHE ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=1
      ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CORAY_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CORAY_CCACHE})
endif()

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(CORAY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(CORAY_SANITIZE)
  # stb_image copies a zero-length first IDAT chunk (legal PNG) with memcpy(NULL, src,
  # 0): no byte moves, but UBSan's nonnull-attribute check stops the process (found by
  # tests/fuzz/fuzz_texture; regression png_empty_first_idat). Only stb_image's unit
  # leaves out that check.
  set_source_files_properties(src/image/image_read.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=nonnull-attribute)
endif()
if(CORAY_TSAN)
  if(CORAY_SANITIZE)
    message(FATAL_ERROR "CORAY_TSAN and CORAY_SANITIZE cannot be combined")
  endif()
  # Everything but the ISA kernel families (coray_isa_objects: pure computation on the
  # caller's data, the same objects as the release build's, so ccache reuses them):
  # the library's synchronisation, builders and C API, and the suites.
  add_compile_options("$<$<NOT:$<BOOL:$<TARGET_PROPERTY:CORAY_ISA_KERNELS>>>:-fsanitize=thread;-fno-omit-frame-pointer>")
  add_link_options(-fsanitize=thread)
endif()
if(CORAY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "CORAY_FUZZ needs clang (libFuzzer): configure with the fuzz preset")
  endif()
  # Coverage instrumentation everywhere; the targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# The CPU-independent code must not use instructions newer than the x86-64
# baseline: the device dispatches to ISA kernels at run time.
set(CORAY_ISA_FLAGS_scalar "")
set(CORAY_ISA_FLAGS_sse4 -msse4.2 -mpopcnt)
set(CORAY_ISA_FLAGS_avx2 -mavx2 -mfma -mbmi -mbmi2 -mlzcnt -mf16c -mpopcnt)
set(CORAY_ISA_FLAGS_avx512 -mavx512f -mavx512dq -mavx512bw -mavx512vl -mavx512cd
    -mavx2 -mfma -mbmi -mbmi2 -mlzcnt -mf16c -mpopcnt)

# coray_apply_isa_flags(<files>): a test file named *_<isa>.cpp is compiled for that
# ISA, inside the inline namespace coray::isa_<isa> (see src/simd/isa_namespace.h) so
# that inline code compiled for different ISAs never merges at link time. (The
# library's kernels are compiled once per ISA instead: coray_kernels_<isa> below.)
function(coray_apply_isa_flags)
  foreach(f IN LISTS ARGN)
    foreach(isa scalar sse4 avx2 avx512)
      if(f MATCHES "_${isa}\\.(cpp|cc)$")
        set_source_files_properties(${f} PROPERTIES
          COMPILE_OPTIONS "${CORAY_ISA_FLAGS_${isa}}"
          COMPILE_DEFINITIONS "CORAY_ISA_NS=isa_${isa};CORAY_ISA_${isa}=1"
          SKIP_UNITY_BUILD_INCLUSION ON)
      endif()
    endforeach()
  endforeach()
endfunction()

# coray_isa_objects(<prefix> SOURCES <files> [DEFINITIONS <defs>]): one object library
# <prefix>_<isa> per ISA, compiling the files with that ISA's flags, its inline
# namespace and entry-point suffix (src/simd/isa_unit.h), as Embree's build compiles its
# kernels; <prefix>_OBJECTS lists their objects. The library's kernel families are
# compiled so (coray_kernels_<isa> below), and so are the test-support batch kernels
# (tests/kernels/).
function(coray_isa_objects prefix)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "SOURCES;DEFINITIONS")
  set(objects "")
  foreach(isa scalar sse4 avx2 avx512)
    add_library(${prefix}_${isa} OBJECT ${ARG_SOURCES})
    set_target_properties(${prefix}_${isa} PROPERTIES CORAY_ISA_KERNELS ON)
    target_include_directories(${prefix}_${isa} PRIVATE
      ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src ${PROJECT_BINARY_DIR}/generated)
    target_compile_options(${prefix}_${isa} PRIVATE ${CORAY_ISA_FLAGS_${isa}})
    target_compile_definitions(${prefix}_${isa} PRIVATE ${ARG_DEFINITIONS}
      CORAY_ISA_NS=isa_${isa} CORAY_ISA_${isa}=1 CORAY_ISA_SUFFIX=_${isa})
    target_link_libraries(${prefix}_${isa} PRIVATE TBB::tbb Threads::Threads)
    list(APPEND objects $<TARGET_OBJECTS:${prefix}_${isa}>)
  endforeach()
  set(${prefix}_OBJECTS ${objects} PARENT_SCOPE)
endfunction()

find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
find_package(tinyobjloader CONFIG REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(nlohmann_json 3.10 CONFIG REQUIRED)
# tinygltf is used header-only: src/io/tinygltf_impl.cpp compiles its implementation
# without its stb_image (coray's image reader decodes textures), so the package is
# required for its header (/usr/include/tiny_gltf.h) but its shared library is not linked.
find_package(TinyGLTF CONFIG REQUIRED)

# ---------------------------------------------------------------------------
# The library
file(GLOB_RECURSE CORAY_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/src/simd/*.cpp
  ${PROJECT_SOURCE_DIR}/src/math/*.cpp
  ${PROJECT_SOURCE_DIR}/src/accel/*.cpp
  ${PROJECT_SOURCE_DIR}/src/texture/*.cpp
  ${PROJECT_SOURCE_DIR}/src/image/*.cpp
  ${PROJECT_SOURCE_DIR}/src/material/*.cpp
  ${PROJECT_SOURCE_DIR}/src/light/*.cpp
  ${PROJECT_SOURCE_DIR}/src/render/*.cpp
  ${PROJECT_SOURCE_DIR}/src/io/*.cpp
  ${PROJECT_SOURCE_DIR}/src/capi/*.cpp)
# Kernel families: each <family>_kernels_isa.cpp is one source, compiled once per ISA with that
# ISA's flags, inline namespace and entry-point suffix (src/simd/isa_unit.h), as
# Embree's build compiles its kernels; the device's table collects the entry points
# (src/render/isa_kernels.h).
set(CORAY_ISA_KERNEL_SOURCES ${CORAY_SOURCES})
list(FILTER CORAY_ISA_KERNEL_SOURCES INCLUDE REGEX "_kernels_isa\\.cpp$")
list(FILTER CORAY_SOURCES EXCLUDE REGEX "_kernels_isa\\.cpp$")
# The C API's units carry full debug information in every build: the exported
# functions' DWARF types are what the ABI check (abi/, tests/install/check_abi.sh)
# compares against the stored baseline. The kernels stay without it.
file(GLOB CORAY_CAPI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/capi/*.cpp)
set_property(SOURCE ${CORAY_CAPI_SOURCES} APPEND PROPERTY COMPILE_OPTIONS -g)

configure_file(src/capi/version_config.h.in ${PROJECT_BINARY_DIR}/generated/coray_version_config.h @ONLY)

add_library(coray_objects OBJECT ${CORAY_SOURCES})
target_include_directories(coray_objects PUBLIC
  ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src ${PROJECT_BINARY_DIR}/generated)
target_compile_definitions(coray_objects PRIVATE CORAY_BUILDING_LIBRARY=1)
if(CORAY_TSAN)
  target_compile_definitions(coray_objects PRIVATE CORAY_TSAN_BUILD=1)  # src/capi/device.cpp
endif()
target_link_libraries(coray_objects PUBLIC TBB::tbb Threads::Threads)
target_link_libraries(coray_objects PRIVATE tinyobjloader::tinyobjloader OpenEXR::OpenEXR nlohmann_json::nlohmann_json)
if(CORAY_UNITY)
  set_target_properties(coray_objects PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 16)
  # The units that compile a header-only library's implementation (TINYGLTF_, STB_IMAGE_
  # and STB_IMAGE_WRITE_IMPLEMENTATION) stay alone: in a batch the header may already be
  # included without it, and its guard would skip the implementation.
  set_source_files_properties(src/io/tinygltf_impl.cpp src/image/image_read.cpp src/image/image_io.cpp
    PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
endif()
coray_isa_objects(coray_kernels SOURCES ${CORAY_ISA_KERNEL_SOURCES} DEFINITIONS CORAY_BUILDING_LIBRARY=1)
set(CORAY_LIBRARY_OBJECTS $<TARGET_OBJECTS:coray_objects> ${coray_kernels_OBJECTS})

# Internal static archive: every symbol, for the white-box test suites and benches.
add_library(coray_internal STATIC ${CORAY_LIBRARY_OBJECTS})
target_link_libraries(coray_internal PUBLIC coray_objects tinyobjloader::tinyobjloader OpenEXR::OpenEXR
  nlohmann_json::nlohmann_json)

# The shared library exports only coray_* symbols, versioned (see src/capi/coray.map).
set(CORAY_SOVERSION 0)
set(CORAY_MAP ${PROJECT_SOURCE_DIR}/src/capi/coray.map)
add_library(coray SHARED ${CORAY_LIBRARY_OBJECTS})
target_include_directories(coray PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(coray PRIVATE TBB::tbb Threads::Threads tinyobjloader::tinyobjloader OpenEXR::OpenEXR)
target_link_options(coray PRIVATE "LINKER:--version-script=${CORAY_MAP}")
# clang links the sanitizer runtimes into executables only, so a sanitized shared
# library has undefined __asan_*/__tsan_* symbols that the program resolves.
if(NOT (CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND (CORAY_SANITIZE OR CORAY_TSAN OR CORAY_FUZZ)))
  target_link_options(coray PRIVATE "LINKER:--no-undefined")
endif()
set_target_properties(coray PROPERTIES
  VERSION ${PROJECT_VERSION} SOVERSION ${CORAY_SOVERSION} LINK_DEPENDS ${CORAY_MAP})

if(CORAY_BUILD_STATIC)
  add_library(coray_static STATIC ${CORAY_LIBRARY_OBJECTS})
  set_target_properties(coray_static PROPERTIES OUTPUT_NAME coray)
  target_include_directories(coray_static PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
  target_link_libraries(coray_static PUBLIC TBB::tbb Threads::Threads)
endif()

# ---------------------------------------------------------------------------
# Install: header, library, CMake package, pkg-config file
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(CORAY_INSTALL_TARGETS coray)
if(CORAY_BUILD_STATIC)
  list(APPEND CORAY_INSTALL_TARGETS coray_static)
endif()
# Components: runtime (the shared library), development (header, static archive,
# CMake package, pkg-config file), documentation (docs, licences, C examples).
install(TARGETS ${CORAY_INSTALL_TARGETS} EXPORT corayTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT development
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES include/coray/coray.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/coray COMPONENT development)
install(EXPORT corayTargets NAMESPACE coray:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coray
  COMPONENT development)
configure_package_config_file(cmake/corayConfig.cmake.in
  ${PROJECT_BINARY_DIR}/corayConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coray)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/corayConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/corayConfig.cmake ${PROJECT_BINARY_DIR}/corayConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/coray COMPONENT development)
# The pkg-config file finds its prefix from its own place (${pcfiledir}), so an
# installed tree can be moved and still be found.
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  message(FATAL_ERROR "CMAKE_INSTALL_LIBDIR must be relative to the prefix for a relocatable coray.pc")
endif()
file(RELATIVE_PATH CORAY_PC_TO_PREFIX /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(cmake/coray.pc.in ${PROJECT_BINARY_DIR}/coray.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/coray.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
  COMPONENT development)
install(FILES README.md LICENSE-MIT LICENSE-APACHE DESTINATION ${CMAKE_INSTALL_DOCDIR}
  COMPONENT documentation)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs COMPONENT documentation)
install(DIRECTORY examples/c/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples/c COMPONENT documentation)
# For pkg-config users of the build tree (PKG_CONFIG_PATH=build/release), e.g. coray-sys.
configure_file(cmake/coray-uninstalled.pc.in ${PROJECT_BINARY_DIR}/coray-uninstalled.pc @ONLY)

# ---------------------------------------------------------------------------
# Programs, tests, benches
file(GLOB CORAY_CLI_SOURCES CONFIGURE_DEPENDS src/cli/*.cpp)
if(CORAY_BUILD_CLI AND CORAY_CLI_SOURCES)
  add_executable(coray_cli ${CORAY_CLI_SOURCES})
  set_target_properties(coray_cli PROPERTIES OUTPUT_NAME coray)
  target_link_libraries(coray_cli PRIVATE coray_internal)
  install(TARGETS coray_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
endif()

# The batch kernel tables that the suites and benches share (tests/kernels/).
if(CORAY_BUILD_TESTS OR CORAY_BUILD_BENCH)
  add_subdirectory(tests/kernels)
endif()
if(CORAY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CORAY_BUILD_BENCH)
  add_subdirectory(bench)
endif()
