// The tile-rendering kernels of one ISA (compiled once per ISA: simd/isa_unit.h),
// from render_kernels_impl.h.
#include "render/render_kernels_impl.h"
#include "simd/isa_unit.h"

namespace coray {

const RenderKernels* CORAY_ISA_ENTRY(render_kernels)() {
  static const RenderKernels table = CORAY_ISA_NS::make_render_kernels<kUnitWidth>(kUnitIsaName);
  return &table;
}

}  // namespace coray
