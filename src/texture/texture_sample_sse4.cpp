// The sse4 trilinear texture kernels (native width 4): instantiations only, see
// texture_sample.h and texture_kernels_impl.h.
#include "texture/texture_kernels_impl.h"

namespace coray {

const TextureKernels* texture_kernels_sse4() {
  static const TextureKernels table = CORAY_ISA_NS::make_texture_kernels<4, 4, 8, 8>("sse4");
  return &table;
}

}  // namespace coray
