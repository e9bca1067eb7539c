// The scalar trilinear texture kernels (native width 1): instantiations only, see
// texture_sample.h and texture_kernels_impl.h.
#include "texture/texture_kernels_impl.h"

namespace coray {

const TextureKernels* texture_kernels_scalar() {
  static const TextureKernels table = CORAY_ISA_NS::make_texture_kernels<1, 1, 1, 1>("scalar");
  return &table;
}

}  // namespace coray
