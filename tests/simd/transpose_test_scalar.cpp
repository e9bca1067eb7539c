// simd/transpose.h for every width of a scalar translation unit, against the scalar
// reference (see transpose_cases.h).
#define CORAY_TEST_ISA "scalar"
#include "simd/transpose_cases.h"

int main() {
  if (!coray_test_cpu_has("scalar")) {
    printf("scalar not available on this CPU: suite not run\n");
    return CORAY_TEST_EXIT_NOT_RUN;
  }
  return transpose_test::run_all();
}
