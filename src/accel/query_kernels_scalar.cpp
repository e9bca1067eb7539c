// The scalar query kernels (native width 1): instantiations only, see query_kernels_impl.h.
#include "accel/query_kernels_impl.h"

namespace coray {

const QueryKernels* query_kernels_scalar() {
  static const QueryKernels table = CORAY_ISA_NS::make_query_kernels<1>("scalar");
  return &table;
}

}  // namespace coray
