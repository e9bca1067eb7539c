#include "render/isa_kernels.h"

#include "simd/cpu_isa.h"

namespace coray {

namespace {

// The table of the ISA whose entry points end in `suffix` (simd/isa_unit.h).
#define CORAY_ISA_KERNELS(isa, suffix)                                                             \
  IsaKernels {                                                                                     \
    isa, isa_name(isa), isa_native_width(isa), query_kernels##suffix(), render_kernels##suffix(), \
        adaptive_kernels##suffix(), tonemap_kernels##suffix()                                      \
  }

// Built on first use, and only for the ISAs the CPU runs: the tables' static
// initialisers run code compiled for their ISA.
const IsaKernels* table_of(CorayIsa isa) {
  switch (isa) {
    case CORAY_ISA_SCALAR: {
      static const IsaKernels table = CORAY_ISA_KERNELS(CORAY_ISA_SCALAR, _scalar);
      return &table;
    }
    case CORAY_ISA_SSE4: {
      static const IsaKernels table = CORAY_ISA_KERNELS(CORAY_ISA_SSE4, _sse4);
      return &table;
    }
    case CORAY_ISA_AVX2: {
      static const IsaKernels table = CORAY_ISA_KERNELS(CORAY_ISA_AVX2, _avx2);
      return &table;
    }
    case CORAY_ISA_AVX512: {
      static const IsaKernels table = CORAY_ISA_KERNELS(CORAY_ISA_AVX512, _avx512);
      return &table;
    }
    default: return nullptr;
  }
}

#undef CORAY_ISA_KERNELS

}  // namespace

const IsaKernels* isa_kernels(CorayIsa isa) { return cpu_runs(isa) ? table_of(isa) : nullptr; }

}  // namespace coray
