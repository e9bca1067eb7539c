// The avx2 trilinear texture kernels (native width 8): instantiations only, see
// texture_sample.h and texture_kernels_impl.h.
#include "texture/texture_kernels_impl.h"

namespace coray {

const TextureKernels* texture_kernels_avx2() {
  static const TextureKernels table = CORAY_ISA_NS::make_texture_kernels<8, 4, 8, 16>("avx2");
  return &table;
}

}  // namespace coray
