// fast_math.h error sweeps, compiled for avx2 (see fast_math_cases.h).
#define CORAY_TEST_ISA "avx2"
#include "simd/fast_math_cases.h"

int main() {
  if (!coray_test_cpu_has("avx2")) {
    printf("avx2 not available on this CPU: suite not run\n");
    return CORAY_TEST_EXIT_NOT_RUN;
  }
  return fast_math_test::run_all();
}
