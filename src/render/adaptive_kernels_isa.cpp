// The adaptive anti-aliasing kernels of one ISA (compiled once per ISA:
// simd/isa_unit.h), from adaptive_kernels_impl.h.
#include "render/adaptive_kernels_impl.h"
#include "simd/isa_unit.h"

namespace coray {

const AdaptiveKernels* CORAY_ISA_ENTRY(adaptive_kernels)() {
  static const AdaptiveKernels table = CORAY_ISA_NS::make_adaptive_kernels<kUnitWidth>(kUnitIsaName);
  return &table;
}

}  // namespace coray
