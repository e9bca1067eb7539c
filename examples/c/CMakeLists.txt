# The C examples, built against an installed coray through its CMake package:
#   cmake -S examples/c -B build-examples -DCMAKE_PREFIX_PATH=/path/to/prefix
#   cmake --build build-examples
cmake_minimum_required(VERSION 3.16)
project(coray_examples C)
set(CMAKE_C_STANDARD 99)
find_package(coray 0.1 REQUIRED)
foreach(example first_program render_scene)
  add_executable(${example} ${example}.c)
  target_link_libraries(${example} PRIVATE coray::coray m)
endforeach()
