// The avx2 adaptive anti-aliasing tile kernels (native width 8): instantiations only,
// see adaptive_kernels_impl.h.
#include "render/adaptive_kernels_impl.h"

namespace coray {

const AdaptiveKernels* adaptive_kernels_avx2() {
  static const AdaptiveKernels table = CORAY_ISA_NS::make_adaptive_kernels<8>("avx2");
  return &table;
}

}  // namespace coray
