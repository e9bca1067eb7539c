// The avx2 tone-mapping kernels (W = 8): instantiations only, see tonemap_impl.h.
#include "image/tonemap_impl.h"

namespace coray {

const TonemapKernels* tonemap_kernels_avx2() {
  static const TonemapKernels table = CORAY_ISA_NS::make_tonemap_kernels<8>("avx2");
  return &table;
}

}  // namespace coray
