#include "capi/isa_dispatch.h"

namespace coray {

uint32_t cpu_isa_bits() {
  static const uint32_t bits = [] {
    __builtin_cpu_init();
    uint32_t b = 1;
    if (__builtin_cpu_supports("sse4.2") && __builtin_cpu_supports("popcnt")) b |= 2;
    if ((b & 2) && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
        __builtin_cpu_supports("bmi2"))
      b |= 4;
    if ((b & 4) && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
        __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl"))
      b |= 8;
    return b;
  }();
  return bits;
}

static uint32_t isa_bit(CorayIsa isa) {
  switch (isa) {
    case CORAY_ISA_SCALAR: return 1;
    case CORAY_ISA_SSE4: return 2;
    case CORAY_ISA_AVX2: return 4;
    case CORAY_ISA_AVX512: return 8;
    default: return 0;
  }
}

bool cpu_supports(CorayIsa isa) { return (cpu_isa_bits() & isa_bit(isa)) != 0; }

const QueryKernels* kernels_for(CorayIsa isa) {
  switch (isa) {
    case CORAY_ISA_SCALAR: return query_kernels_scalar();
    case CORAY_ISA_SSE4: return query_kernels_sse4();
    case CORAY_ISA_AVX2: return query_kernels_avx2();
    case CORAY_ISA_AVX512: return query_kernels_avx512();
    default: return nullptr;
  }
}

CorayIsa widest_cpu_isa() {
  const CorayIsa order[] = {CORAY_ISA_AVX512, CORAY_ISA_AVX2, CORAY_ISA_SSE4, CORAY_ISA_SCALAR};
  for (CorayIsa isa : order)
    if (cpu_supports(isa) && kernels_for(isa)) return isa;
  return CORAY_ISA_SCALAR;
}

}  // namespace coray
