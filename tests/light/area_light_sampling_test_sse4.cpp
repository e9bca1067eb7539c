// light/area_light_sampling.h for every width of a sse4 translation unit, against the
// double-precision reference, and its near-field accuracy (see
// area_light_sampling_cases.h).
#define CORAY_TEST_ISA "sse4"
#include "area_light_sampling_cases.h"

// main() is tests/isa_suite_main.cpp: it checks the CPU before any code of this unit runs.
int coray_isa_suite_main() { return area_light_sampling_test::run_all(); }
