// The scalar tone-mapping kernels (W = 1): instantiations only, see tonemap_impl.h.
#include "image/tonemap_impl.h"

namespace coray {

const TonemapKernels* tonemap_kernels_scalar() {
  static const TonemapKernels table = CORAY_ISA_NS::make_tonemap_kernels<1>("scalar");
  return &table;
}

}  // namespace coray
