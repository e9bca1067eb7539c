// fast_math.h error sweeps, compiled for scalar (see fast_math_cases.h).
#define CORAY_TEST_ISA "scalar"
#include "simd/fast_math_cases.h"

int main() {
  if (!coray_test_cpu_has("scalar")) {
    printf("scalar not available on this CPU: suite not run\n");
    return CORAY_TEST_EXIT_NOT_RUN;
  }
  return fast_math_test::run_all();
}
