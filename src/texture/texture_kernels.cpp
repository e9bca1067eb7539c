#include "texture/texture_kernels.h"

#include <cstring>

namespace coray {
namespace {

bool cpu_runs(const char* isa) {
  __builtin_cpu_init();
  if (std::strcmp(isa, "scalar") == 0) return true;
  const bool sse4 = __builtin_cpu_supports("sse4.2") && __builtin_cpu_supports("popcnt");
  if (std::strcmp(isa, "sse4") == 0) return sse4;
  const bool avx2 = sse4 && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
                    __builtin_cpu_supports("bmi2") && __builtin_cpu_supports("f16c");
  if (std::strcmp(isa, "avx2") == 0) return avx2;
  if (std::strcmp(isa, "avx512") == 0)
    return avx2 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl");
  return false;
}

}  // namespace

const TextureKernels* texture_kernels_for(const char* isa_name) {
  if (!isa_name || !cpu_runs(isa_name)) return nullptr;
  if (std::strcmp(isa_name, "scalar") == 0) return texture_kernels_scalar();
  if (std::strcmp(isa_name, "sse4") == 0) return texture_kernels_sse4();
  if (std::strcmp(isa_name, "avx2") == 0) return texture_kernels_avx2();
  return texture_kernels_avx512();
}

const TextureKernels* texture_kernels_best() {
  static const TextureKernels* best = [] {
    for (const char* isa : {"avx512", "avx2", "sse4"})
      if (const TextureKernels* k = texture_kernels_for(isa)) return k;
    return texture_kernels_scalar();
  }();
  return best;
}

}  // namespace coray
