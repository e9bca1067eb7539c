// math/sampling_packet.h for every width of a sse4 translation unit, against the
// scalar cmj_sample (see sampling_packet_cases.h).
#define CORAY_TEST_ISA "sse4"
#include "sampling_packet_cases.h"

int main() {
  if (!coray_test_cpu_has("sse4")) {
    printf("SSE4 not available on this CPU: suite not run\n");
    return CORAY_TEST_EXIT_NOT_RUN;
  }
  return sampling_packet_test::run_all();
}
