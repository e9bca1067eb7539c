// fast_math.h error sweeps, compiled for avx512 (see fast_math_cases.h).
#define CORAY_TEST_ISA "avx512"
#include "simd/fast_math_cases.h"

// main() is tests/isa_suite_main.cpp: it checks the CPU before any code of this unit runs.
int coray_isa_suite_main() { return fast_math_test::run_all(); }
