// simd/transpose.h for every width of a avx2 translation unit, against the scalar
// reference (see transpose_cases.h).
#define CORAY_TEST_ISA "avx2"
#include "simd/transpose_cases.h"

// main() is tests/isa_suite_main.cpp: it checks the CPU before any code of this unit runs.
int coray_isa_suite_main() { return transpose_test::run_all(); }
