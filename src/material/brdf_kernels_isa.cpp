// The tabulated-BRDF kernels of one ISA (compiled once per ISA: simd/isa_unit.h),
// from brdf_table_eval.h.
#include "material/brdf_table_eval.h"
#include "simd/isa_unit.h"

namespace coray {

const BrdfKernels* CORAY_ISA_ENTRY(brdf_kernels)() {
  static const BrdfKernels table =
      CORAY_ISA_NS::make_brdf_kernels<kUnitWidth, kUnitLanes4, kUnitLanes8, kUnitLanes16>(kUnitIsaName);
  return &table;
}

}  // namespace coray
