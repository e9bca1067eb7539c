# The batch kernel tables of the suites and benches (batch_kernels.h): compiled once per
# ISA as the library's kernels are, into a static archive that only the test and bench
# programs link (never libcoray.so, coray_internal or the install).
coray_isa_objects(coray_batch_kernels SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/batch_kernels_isa.cpp)
add_library(coray_batch_kernels STATIC ${CMAKE_CURRENT_SOURCE_DIR}/batch_kernels.cpp ${coray_batch_kernels_OBJECTS})
target_link_libraries(coray_batch_kernels PUBLIC coray_internal)
