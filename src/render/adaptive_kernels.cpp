// The pick of the adaptive anti-aliasing kernel table for an ISA name.
#include "render/adaptive_kernels.h"

#include <cstring>

#include "simd/cpu_isa.h"

namespace coray {

const AdaptiveKernels* adaptive_kernels_for(const char* isa_name) {
  if (!cpu_runs_isa(isa_name)) return nullptr;
  if (std::strcmp(isa_name, "scalar") == 0) return adaptive_kernels_scalar();
  if (std::strcmp(isa_name, "sse4") == 0) return adaptive_kernels_sse4();
  if (std::strcmp(isa_name, "avx2") == 0) return adaptive_kernels_avx2();
  return adaptive_kernels_avx512();
}

}  // namespace coray
