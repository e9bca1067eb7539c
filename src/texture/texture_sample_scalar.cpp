// The scalar trilinear texture kernels (native width 1): instantiations only, see
// texture_sample.h.
#include "texture/texture_kernels.h"
#include "texture/texture_sample.h"

CORAY_ISA_BEGIN
namespace {
template <int W>
void sample_w(const MipView& tex, WrapMode wrap_u, WrapMode wrap_v, const TextureLookups& q) {
  sample_trilinear_stream<W>(tex, wrap_u, wrap_v, q.u, q.v, q.footprint, q.r, q.g, q.b, q.a, q.count);
}
}  // namespace
CORAY_ISA_END

namespace coray {

const TextureKernels* texture_kernels_scalar() {
  static const TextureKernels table{"scalar", 1,
                                    {CORAY_ISA_NS::sample_w<1>, CORAY_ISA_NS::sample_w<1>, CORAY_ISA_NS::sample_w<1>, CORAY_ISA_NS::sample_w<1>},
                                    {1, 1, 1, 1},
                                    CORAY_ISA_NS::sample_w<1>};
  return &table;
}

}  // namespace coray
