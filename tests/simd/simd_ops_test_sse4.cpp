// Every SIMD operation of every width available to a sse4 translation unit, checked
// against the W = 1 scalar reference (see simd_ops_cases.h).
#define CORAY_TEST_ISA "sse4"
#include "simd/simd_ops_cases.h"

int main() {
  if (!coray_test_cpu_has("sse4")) {
    printf("sse4 not available on this CPU: suite not run\n");
    return CORAY_TEST_EXIT_NOT_RUN;
  }
  return simd_ops_test::run_all();
}
