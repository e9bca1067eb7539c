#include "render/isa_kernels.h"

#include "simd/cpu_isa.h"

namespace coray {

namespace {

IsaKernels make_isa_kernels(CorayIsa isa, const QueryKernels* query, const RenderKernels* render,
                            const AdaptiveKernels* adaptive, const TonemapKernels* tonemap,
                            const TextureKernels* texture, const BrdfKernels* brdf,
                            const GoniometricKernels* goniometric) {
  return IsaKernels{isa,     isa_name(isa), isa_native_width(isa), query, render, adaptive,
                    tonemap, texture,       brdf,                  goniometric};
}

// Built on first use, and only for the ISAs the CPU runs: the tables' static
// initialisers run code compiled for their ISA.
const IsaKernels* table_of(CorayIsa isa) {
  switch (isa) {
    case CORAY_ISA_SCALAR: {
      static const IsaKernels t = make_isa_kernels(isa, query_kernels_scalar(), render_kernels_scalar(),
                                                   adaptive_kernels_scalar(), tonemap_kernels_scalar(),
                                                   texture_kernels_scalar(), brdf_kernels_scalar(),
                                                   goniometric_kernels_scalar());
      return &t;
    }
    case CORAY_ISA_SSE4: {
      static const IsaKernels t = make_isa_kernels(isa, query_kernels_sse4(), render_kernels_sse4(),
                                                   adaptive_kernels_sse4(), tonemap_kernels_sse4(),
                                                   texture_kernels_sse4(), brdf_kernels_sse4(),
                                                   goniometric_kernels_sse4());
      return &t;
    }
    case CORAY_ISA_AVX2: {
      static const IsaKernels t = make_isa_kernels(isa, query_kernels_avx2(), render_kernels_avx2(),
                                                   adaptive_kernels_avx2(), tonemap_kernels_avx2(),
                                                   texture_kernels_avx2(), brdf_kernels_avx2(),
                                                   goniometric_kernels_avx2());
      return &t;
    }
    case CORAY_ISA_AVX512: {
      static const IsaKernels t = make_isa_kernels(isa, query_kernels_avx512(), render_kernels_avx512(),
                                                   adaptive_kernels_avx512(), tonemap_kernels_avx512(),
                                                   texture_kernels_avx512(), brdf_kernels_avx512(),
                                                   goniometric_kernels_avx512());
      return &t;
    }
    default: return nullptr;
  }
}

}  // namespace

const IsaKernels* isa_kernels(CorayIsa isa) { return cpu_runs(isa) ? table_of(isa) : nullptr; }

}  // namespace coray
