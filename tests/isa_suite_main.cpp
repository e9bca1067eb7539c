// main() of every per-ISA suite (tests/<layer>/<name>_test_<isa>.cpp). It is compiled
// without the ISA's flags on purpose: a main() built with -mavx512f may run AVX-512
// instructions in its own prologue (ASan poisons stack frames with vmovdqu8) before
// any CPU check in it could run. The suite's cases live in the ISA unit, behind
// coray_isa_suite_main(), which is only called once the CPU is known to have the ISA.
#include <cstdio>

#include "test_util.h"

#ifndef CORAY_TEST_SUITE_ISA
#error "tests/CMakeLists.txt defines CORAY_TEST_SUITE_ISA for each per-ISA suite"
#endif

int coray_isa_suite_main();

int main() {
  if (!coray_test_cpu_has(CORAY_TEST_SUITE_ISA)) {
    std::printf("%s not available on this CPU: suite not run\n", CORAY_TEST_SUITE_ISA);
    return CORAY_TEST_EXIT_NOT_RUN;
  }
  return coray_isa_suite_main();
}
