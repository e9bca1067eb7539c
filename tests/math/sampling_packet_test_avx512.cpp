// math/sampling_packet.h for every width of a avx512 translation unit, against the
// scalar cmj_sample (see sampling_packet_cases.h).
#define CORAY_TEST_ISA "avx512"
#include "sampling_packet_cases.h"

// main() is tests/isa_suite_main.cpp: it checks the CPU before any code of this unit runs.
int coray_isa_suite_main() { return sampling_packet_test::run_all(); }
