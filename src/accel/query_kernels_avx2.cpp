// The avx2 query kernels (native width 8): instantiations only, see query_kernels_impl.h.
#include "accel/query_kernels_impl.h"

namespace coray {

const QueryKernels* query_kernels_avx2() {
  static const QueryKernels table = CORAY_ISA_NS::make_query_kernels<8>("avx2");
  return &table;
}

}  // namespace coray
