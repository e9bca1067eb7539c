// The query kernels of one ISA (compiled once per ISA: simd/isa_unit.h), from
// query_kernels_impl.h.
#include "accel/query_kernels_impl.h"
#include "simd/isa_unit.h"

namespace coray {

const QueryKernels* CORAY_ISA_ENTRY(query_kernels)() {
  static const QueryKernels table = CORAY_ISA_NS::make_query_kernels<kUnitWidth>(kUnitIsaName);
  return &table;
}

}  // namespace coray
