// The tone-mapping kernels of one ISA (compiled once per ISA: simd/isa_unit.h),
// from tonemap_impl.h.
#include "image/tonemap_impl.h"
#include "simd/isa_unit.h"

namespace coray {

const TonemapKernels* CORAY_ISA_ENTRY(tonemap_kernels)() {
  static const TonemapKernels table = CORAY_ISA_NS::make_tonemap_kernels<kUnitWidth>(kUnitIsaName);
  return &table;
}

}  // namespace coray
