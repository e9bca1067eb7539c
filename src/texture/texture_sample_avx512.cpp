// The avx512 trilinear texture kernels (native width 16): instantiations only, see
// texture_sample.h and texture_kernels_impl.h.
#include "texture/texture_kernels_impl.h"

namespace coray {

const TextureKernels* texture_kernels_avx512() {
  static const TextureKernels table = CORAY_ISA_NS::make_texture_kernels<16, 4, 8, 16>("avx512");
  return &table;
}

}  // namespace coray
