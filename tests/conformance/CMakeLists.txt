# Conformance: the C runner (conformance_test.cpp, registered by tests/CMakeLists.txt
# with CORAY_CONFORMANCE_OUT set) plus the Python and Rust runners, and the
# cross-binding bit-identity check, added here as the bindings land.
set(CORAY_CONFORMANCE_OUT ${PROJECT_BINARY_DIR}/conformance)
