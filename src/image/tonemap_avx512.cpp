// The avx512 tone-mapping kernels (W = 16): instantiations only, see tonemap_impl.h.
#include "image/tonemap_impl.h"

namespace coray {

const TonemapKernels* tonemap_kernels_avx512() {
  static const TonemapKernels table = CORAY_ISA_NS::make_tonemap_kernels<16>("avx512");
  return &table;
}

}  // namespace coray
