// math/offset_ray.h for every width of an avx2 translation unit, against the paper's
// scalar offset_ray (see offset_ray_cases.h).
#define CORAY_TEST_ISA "avx2"
#include "offset_ray_cases.h"

// main() is tests/isa_suite_main.cpp: it checks the CPU before any code of this unit runs.
int coray_isa_suite_main() { return offset_ray_test::run_all(); }
