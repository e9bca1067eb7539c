// Every SIMD operation of every width available to a avx512 translation unit, checked
// against the W = 1 scalar reference (see simd_ops_cases.h).
#define CORAY_TEST_ISA "avx512"
#include "simd/simd_ops_cases.h"

int main() {
  if (!coray_test_cpu_has("avx512")) {
    printf("AVX-512 not available on this CPU: suite not run\n");
    return CORAY_TEST_EXIT_NOT_RUN;
  }
  return simd_ops_test::run_all();
}
