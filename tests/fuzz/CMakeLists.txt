# The fuzz targets (tests/fuzz/README.md). Each fuzz_<name>.cpp defines
# LLVMFuzzerTestOneInput over the public C API.
# - Every build: fuzz_<name>_replay runs it on its seeds (seeds.txt) and on the inputs
#   of its past findings (regressions/<name>/), as a CTest (label native), so the
#   ASan+UBSan suites replay them too.
# - CORAY_FUZZ (the fuzz preset, clang): fuzz_<name> is the libFuzzer binary that
#   tests/fuzz/run_fuzz.sh runs (make fuzz, .ci/run).
file(GLOB CORAY_FUZZ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/seeds.txt CORAY_FUZZ_SEED_LINES REGEX "^[a-z_]+ ")
foreach(src IN LISTS CORAY_FUZZ_SOURCES)
  get_filename_component(target ${src} NAME_WE)
  string(REGEX REPLACE "^fuzz_" "" name ${target})
  set(seeds "")
  foreach(line IN LISTS CORAY_FUZZ_SEED_LINES)
    if(line MATCHES "^${name} (.+)$")
      file(GLOB matched ${PROJECT_SOURCE_DIR}/${CMAKE_MATCH_1})
      list(APPEND seeds ${matched})
    endif()
  endforeach()
  if(NOT seeds)
    message(FATAL_ERROR "tests/fuzz/seeds.txt gives fuzz target ${name} no seeds")
  endif()
  file(GLOB regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}/*)
  add_executable(${target}_replay ${src} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
  target_link_libraries(${target}_replay PRIVATE coray_internal)
  add_test(NAME fuzz_replay_${name} COMMAND ${target}_replay ${seeds} ${regressions})
  set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS "native;fuzz")
  if(CORAY_FUZZ)
    add_executable(${target} ${src})
    target_link_libraries(${target} PRIVATE coray_internal)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
