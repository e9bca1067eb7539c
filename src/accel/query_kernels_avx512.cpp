// The avx512 query kernels (native width 16): instantiations only, see query_kernels_impl.h.
#include "accel/query_kernels_impl.h"

namespace coray {

const QueryKernels* query_kernels_avx512() {
  static const QueryKernels table = CORAY_ISA_NS::make_query_kernels<16>("avx512");
  return &table;
}

}  // namespace coray
