// Every SIMD operation of every width available to a avx2 translation unit, checked
// against the W = 1 scalar reference (see simd_ops_cases.h).
#define CORAY_TEST_ISA "avx2"
#include "simd/simd_ops_cases.h"

// main() is tests/isa_suite_main.cpp: it checks the CPU before any code of this unit runs.
int coray_isa_suite_main() { return simd_ops_test::run_all(); }
