// light/sun_disk_sampling.h (through AreaLightSampler) for every width of a avx2
// translation unit, against the double-precision map and the scalar form, and its
// accuracy (see sun_disk_sampling_cases.h).
#define CORAY_TEST_ISA "avx2"
#include "sun_disk_sampling_cases.h"

// main() is tests/isa_suite_main.cpp: it checks the CPU before any code of this unit runs.
int coray_isa_suite_main() { return sun_disk_sampling_test::run_all(); }
