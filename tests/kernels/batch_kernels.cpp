#include "batch_kernels.h"

#include "simd/cpu_isa.h"

namespace coray {

const BatchKernels* batch_kernels(CorayIsa isa) {
  if (!cpu_runs(isa)) return nullptr;
  switch (isa) {
    case CORAY_ISA_SCALAR: return batch_kernels_scalar();
    case CORAY_ISA_SSE4: return batch_kernels_sse4();
    case CORAY_ISA_AVX2: return batch_kernels_avx2();
    case CORAY_ISA_AVX512: return batch_kernels_avx512();
    default: return nullptr;
  }
}

}  // namespace coray
