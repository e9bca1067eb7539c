// The one CPU-feature rule (src/simd/cpu_isa.h): scalar always runs, each ISA implies
// the narrower ones, the widest is the highest bit, names round-trip, and what the
// rule reads with CPUID agrees with the compiler's own feature test for every feature
// it needs.
#include <cstring>

#include "simd/cpu_isa.h"
#include "test_util.h"

using namespace coray;

static void scalar_runs_and_isas_nest(void**) {
  assert_true(cpu_runs(CORAY_ISA_SCALAR));
  const uint32_t bits = cpu_isa_bits();
  assert_true(bits & 1u);
  for (int i = 1; i < 4; ++i)
    if (cpu_runs(kAllIsas[i])) assert_true(cpu_runs(kAllIsas[i - 1]));
  for (int i = 0; i < 4; ++i) assert_int_equal(cpu_runs(kAllIsas[i]), (bits >> i) & 1u);
  const CorayIsa best = cpu_best_isa();
  assert_true(cpu_runs(best));
  for (int i = 0; i < 4; ++i)
    if (cpu_runs(kAllIsas[i])) assert_true(isa_native_width(kAllIsas[i]) <= isa_native_width(best));
  assert_false(cpu_runs(CorayIsa(3)));
  assert_false(cpu_runs(CORAY_ISA_FORCE32));
  std::printf("cpu runs: bits 0x%x, best %s\n", bits, isa_name(best));
}

static void names_round_trip(void**) {
  for (CorayIsa isa : kAllIsas) {
    CorayIsa back = CORAY_ISA_FORCE32;
    assert_true(isa_from_name(isa_name(isa), &back));
    assert_int_equal(back, isa);
  }
  CorayIsa isa = CORAY_ISA_FORCE32;
  assert_true(isa_from_name("sse4.2", &isa));
  assert_int_equal(isa, CORAY_ISA_SSE4);
  assert_false(isa_from_name("avx3", &isa));
  assert_false(isa_from_name(nullptr, &isa));
  assert_string_equal(isa_name(CorayIsa(3)), "unknown");
  assert_int_equal(isa_native_width(CORAY_ISA_AVX512), 16);
  assert_int_equal(isa_native_width(CorayIsa(3)), 0);
}

// GCC's __builtin_cpu_supports knows every feature the rule needs; clang's does not
// know f16c, so there the AVX2 row checks the others.
static void cpuid_agrees_with_the_compiler(void**) {
  __builtin_cpu_init();
  if (cpu_runs(CORAY_ISA_SSE4)) assert_true(__builtin_cpu_supports("sse4.2") && __builtin_cpu_supports("popcnt"));
  if (cpu_runs(CORAY_ISA_AVX2)) {
    assert_true(__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") &&
                __builtin_cpu_supports("bmi2"));
#if !defined(__clang__)
    assert_true(__builtin_cpu_supports("f16c"));
#endif
  }
  if (cpu_runs(CORAY_ISA_AVX512))
    assert_true(__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
                __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl") &&
                __builtin_cpu_supports("avx512cd"));
  // And the other way: where the compiler sees every feature, the rule runs the ISA
  // (the OS saving the AVX state is implied by __builtin_cpu_supports as well).
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi") &&
      __builtin_cpu_supports("bmi2") && __builtin_cpu_supports("popcnt") && __builtin_cpu_supports("sse4.2")) {
#if !defined(__clang__)
    if (__builtin_cpu_supports("f16c")) assert_true(cpu_runs(CORAY_ISA_AVX2));
#endif
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(scalar_runs_and_isas_nest),
      cmocka_unit_test(names_round_trip),
      cmocka_unit_test(cpuid_agrees_with_the_compiler),
  };
  return cmocka_run_group_tests(tests, nullptr, nullptr);
}
