// The avx512 adaptive anti-aliasing tile kernels (native width 16): instantiations only,
// see adaptive_kernels_impl.h.
#include "render/adaptive_kernels_impl.h"

namespace coray {

const AdaptiveKernels* adaptive_kernels_avx512() {
  static const AdaptiveKernels table = CORAY_ISA_NS::make_adaptive_kernels<16>("avx512");
  return &table;
}

}  // namespace coray
