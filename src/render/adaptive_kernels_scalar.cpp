// The scalar adaptive anti-aliasing tile kernels (native width 1): instantiations only,
// see adaptive_kernels_impl.h.
#include "render/adaptive_kernels_impl.h"

namespace coray {

const AdaptiveKernels* adaptive_kernels_scalar() {
  static const AdaptiveKernels table = CORAY_ISA_NS::make_adaptive_kernels<1>("scalar");
  return &table;
}

}  // namespace coray
