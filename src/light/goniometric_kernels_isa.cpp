// The goniometric web lookups of one ISA (compiled once per ISA: simd/isa_unit.h),
// from goniometric_kernels_impl.h.
#include "light/goniometric_kernels_impl.h"
#include "simd/isa_unit.h"

namespace coray {

const GoniometricKernels* CORAY_ISA_ENTRY(goniometric_kernels)() {
  static const GoniometricKernels table =
      CORAY_ISA_NS::make_goniometric_kernels<kUnitWidth, kUnitLanes4, kUnitLanes8, kUnitLanes16>(kUnitIsaName);
  return &table;
}

}  // namespace coray
