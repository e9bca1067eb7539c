# Conformance: the C runner (conformance_test.cpp, registered by tests/CMakeLists.txt
# with CORAY_CONFORMANCE_OUT set), the Python and Rust runners (each binding's test
# suite, which includes its conformance runner), and the cross-binding check that the
# recorded ray batches and renders gave bit-identical results in all three.
set(CORAY_CONFORMANCE_OUT ${PROJECT_BINARY_DIR}/conformance)
find_package(Python3 COMPONENTS Interpreter)

# Old records must not pass for new ones: every run starts from an empty folder.
add_test(NAME conformance_clean_records COMMAND ${CMAKE_COMMAND} -E rm -rf ${CORAY_CONFORMANCE_OUT})
set_tests_properties(conformance_clean_records PROPERTIES FIXTURES_SETUP conformance_out LABELS "conformance")

set(binding_tests "")
if(EXISTS ${PROJECT_SOURCE_DIR}/bindings/python/run_tests.sh)
  add_test(NAME binding_python
    COMMAND bash ${PROJECT_SOURCE_DIR}/bindings/python/run_tests.sh ${PROJECT_BINARY_DIR}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  list(APPEND binding_tests binding_python)
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/bindings/rust/run_tests.sh)
  add_test(NAME binding_rust
    COMMAND bash ${PROJECT_SOURCE_DIR}/bindings/rust/run_tests.sh ${PROJECT_BINARY_DIR}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  list(APPEND binding_tests binding_rust)
endif()
foreach(t IN LISTS binding_tests)
  set_tests_properties(${t} PROPERTIES LABELS "binding;conformance" TIMEOUT 1500
    ENVIRONMENT "CORAY_CONFORMANCE_OUT=${CORAY_CONFORMANCE_OUT}" FIXTURES_REQUIRED conformance_out)
endforeach()

# The Python wheel as a user gets it (`ctest -L python`, `-L install`): pip builds it
# (scikit-build-core compiles libcoray into it; incremental in bindings/python/build,
# else ccache), then it is installed into a fresh venv in /tmp and imported and
# rendering from another folder. PROCESSORS 2: its compile has the machine alone.
if(EXISTS ${PROJECT_SOURCE_DIR}/bindings/python/check_wheel.sh)
  add_test(NAME python_wheel_install
    COMMAND bash ${PROJECT_SOURCE_DIR}/bindings/python/check_wheel.sh ${PROJECT_BINARY_DIR}/python-dist
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_wheel_install PROPERTIES LABELS "install;python" TIMEOUT 1500 PROCESSORS 2)
  if(TEST binding_python)
    set_property(TEST binding_python APPEND PROPERTY LABELS python)
  endif()
endif()

add_test(NAME conformance_bit_identical
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/compare_records.py ${CORAY_CONFORMANCE_OUT}
          c ${binding_tests})
set_tests_properties(conformance_bit_identical PROPERTIES LABELS "conformance" FIXTURES_REQUIRED conformance_out
  DEPENDS "conformance_conformance_test;${binding_tests}")
