// Traversal kernels of the avx2 table (built into the library for that ISA; this file
// needs no ISA flags, so its CPU check runs safely anywhere) against the brute-force reference (see
// brute_force.h for the rules and tolerances). Exits 77 on a CPU without avx2.
#include "accel/brute_force.h"

#include "test_util.h"

using namespace coray_test;

static void random_scenes_avx2(void**) {
  const coray::QueryKernels* k = coray::query_kernels_avx2();
  assert_non_null(k);
  for (uint32_t seed : {11u, 12u}) {
    World w;
    build_world(w, seed, 2048);
    assert_true(run_world_suite(*k, w, "random world"));
  }
}

int main() {
  if (!coray_test_cpu_has("avx2")) {
    std::printf("traverse_avx2_test: this CPU lacks avx2; not run\n");
    return CORAY_TEST_EXIT_NOT_RUN;
  }
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(random_scenes_avx2),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
