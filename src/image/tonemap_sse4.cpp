// The sse4 tone-mapping kernels (W = 4): instantiations only, see tonemap_impl.h.
#include "image/tonemap_impl.h"

namespace coray {

const TonemapKernels* tonemap_kernels_sse4() {
  static const TonemapKernels table = CORAY_ISA_NS::make_tonemap_kernels<4>("sse4");
  return &table;
}

}  // namespace coray
