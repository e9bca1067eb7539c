// The trilinear texture kernels of one ISA (compiled once per ISA: simd/isa_unit.h),
// from texture_sample.h and texture_kernels_impl.h.
#include "texture/texture_kernels_impl.h"
#include "simd/isa_unit.h"

namespace coray {

const TextureKernels* CORAY_ISA_ENTRY(texture_kernels)() {
  static const TextureKernels table =
      CORAY_ISA_NS::make_texture_kernels<kUnitWidth, kUnitLanes4, kUnitLanes8, kUnitLanes16>(kUnitIsaName);
  return &table;
}

}  // namespace coray
