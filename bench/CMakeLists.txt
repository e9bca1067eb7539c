# Benchmark programs; `make bench` runs them and writes CSV + PNG under build/bench/.
# Every bench/*.cpp is one program (area_light_bench, light_bench, ...); headers such
# as bench_util.h are shared by several and found next to them.
file(GLOB CORAY_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
find_package(embree 3 QUIET)
foreach(src IN LISTS CORAY_BENCH_SOURCES)
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE coray_batch_kernels coray_internal)
  # tests/test_data_path.h: the repository's test data (tests/data), as the suites read it.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE CORAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  if(embree_FOUND)
    target_link_libraries(${name} PRIVATE embree)
    target_compile_definitions(${name} PRIVATE CORAY_HAVE_EMBREE=1)
  endif()
endforeach()

# bench/peers/: the tools of the POV-Ray and Cycles comparison (peer_bench.py), which
# read coray's scenes and images with the library's own loaders.
foreach(name scene_flatten image_to_npy)
  add_executable(${name} ${CMAKE_CURRENT_SOURCE_DIR}/peers/${name}.cpp)
  target_link_libraries(${name} PRIVATE coray_internal)
endforeach()
