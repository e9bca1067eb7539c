// The sse4 adaptive anti-aliasing tile kernels (native width 4): instantiations only,
// see adaptive_kernels_impl.h.
#include "render/adaptive_kernels_impl.h"

namespace coray {

const AdaptiveKernels* adaptive_kernels_sse4() {
  static const AdaptiveKernels table = CORAY_ISA_NS::make_adaptive_kernels<4>("sse4");
  return &table;
}

}  // namespace coray
