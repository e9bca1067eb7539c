// The sse4 query kernels (native width 4): instantiations only, see query_kernels_impl.h.
#include "accel/query_kernels_impl.h"

namespace coray {

const QueryKernels* query_kernels_sse4() {
  static const QueryKernels table = CORAY_ISA_NS::make_query_kernels<4>("sse4");
  return &table;
}

}  // namespace coray
