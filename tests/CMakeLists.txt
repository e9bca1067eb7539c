# Every tests/<layer>/<name>_test.cpp (or <name>_test_<isa>.cpp, compiled for that ISA)
# is one CMocka executable registered with CTest. A test for an ISA the CPU lacks
# exits 77, which CTest reports as "not run" (never as passed).
find_library(CMOCKA_LIB cmocka REQUIRED)
find_path(CMOCKA_INCLUDE cmocka.h REQUIRED)
add_library(coray_cmocka INTERFACE)
target_link_libraries(coray_cmocka INTERFACE ${CMOCKA_LIB})
target_include_directories(coray_cmocka INTERFACE ${CMOCKA_INCLUDE})

file(GLOB_RECURSE CORAY_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp ${CMAKE_CURRENT_SOURCE_DIR}/*_test_*.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/*_test.c)
coray_apply_isa_flags(${CORAY_TEST_SOURCES})
foreach(src IN LISTS CORAY_TEST_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  get_filename_component(dir ${src} DIRECTORY)
  file(RELATIVE_PATH layer ${CMAKE_CURRENT_SOURCE_DIR} ${dir})
  string(REPLACE "/" "_" layer "${layer}")
  set(target "${layer}_${name}")
  add_executable(${target} ${src})
  if(name MATCHES "_test_(scalar|sse4|avx2|avx512)$")
    # The per-ISA suites get a main() built without the ISA's flags (see the file).
    target_sources(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/isa_suite_main.cpp)
    target_compile_definitions(${target} PRIVATE CORAY_TEST_SUITE_ISA="${CMAKE_MATCH_1}")
  endif()
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${target} PRIVATE coray_batch_kernels coray_internal coray_cmocka)
  target_compile_definitions(${target} PRIVATE
    CORAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CORAY_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_test(NAME ${target} COMMAND ${target})
  set_tests_properties(${target} PROPERTIES SKIP_RETURN_CODE 77 LABELS "native;${layer}"
    ENVIRONMENT "CORAY_CONFORMANCE_OUT=${PROJECT_BINARY_DIR}/conformance")
  if(target STREQUAL "conformance_conformance_test")
    set_tests_properties(${target} PROPERTIES FIXTURES_REQUIRED conformance_out)
  endif()
endforeach()

# Optional per-directory additions (install checks, symbol checks, conformance).
foreach(sub install capi conformance fuzz cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

# No #include runs up the layers of src/ (docs/architecture.md gives the order).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME layers_include_only_downwards
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.py ${PROJECT_SOURCE_DIR})
set_tests_properties(layers_include_only_downwards PROPERTIES LABELS "native;layers")
