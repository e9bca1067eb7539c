// fast_math.h error sweeps, compiled for sse4 (see fast_math_cases.h).
#define CORAY_TEST_ISA "sse4"
#include "simd/fast_math_cases.h"

int main() {
  if (!coray_test_cpu_has("sse4")) {
    printf("sse4 not available on this CPU: suite not run\n");
    return CORAY_TEST_EXIT_NOT_RUN;
  }
  return fast_math_test::run_all();
}
