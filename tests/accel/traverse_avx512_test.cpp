// Traversal kernels of the avx512 table (built into the library for that ISA; this file
// needs no ISA flags, so its CPU check runs safely anywhere) against the brute-force reference (see
// brute_force.h for the rules and tolerances). Exits 77 on a CPU without avx512.
#include "accel/brute_force.h"

#include "test_util.h"

using namespace coray_test;

static void random_scenes_avx512(void**) {
  const coray::QueryKernels* k = coray::query_kernels_avx512();
  assert_non_null(k);
  for (uint32_t seed : {11u, 12u}) {
    World w;
    build_world(w, seed, 2048);
    assert_true(run_world_suite(*k, w, "random world"));
  }
}

int main() {
  if (!coray_test_cpu_has("avx512")) {
    std::printf("traverse_avx512_test: this CPU lacks avx512; not run\n");
    return CORAY_TEST_EXIT_NOT_RUN;
  }
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(random_scenes_avx512),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
