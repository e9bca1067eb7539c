// math/sampling_packet.h for every width of a avx512 translation unit, against the
// scalar cmj_sample (see sampling_packet_cases.h).
#define CORAY_TEST_ISA "avx512"
#include "sampling_packet_cases.h"

int main() {
  if (!coray_test_cpu_has("avx512")) {
    printf("AVX512 not available on this CPU: suite not run\n");
    return CORAY_TEST_EXIT_NOT_RUN;
  }
  return sampling_packet_test::run_all();
}
