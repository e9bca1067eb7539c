// The kernel table of one ISA: every kernel family the library runs, compiled for it
// (each family's <family>_kernels_isa.cpp, compiled once per ISA; simd/isa_unit.h). A
// device takes one table at creation, for the ISA its config names or the widest the
// CPU runs (simd/cpu_isa.h, the one rule), and passes it down to every query, render and
// tone mapping; nothing else chooses an ISA. Adding a kernel family is one
// <family>_kernels_isa.cpp and one member here. (Texture, BRDF and goniometric lookups
// have no family of their own: the render kernels inline them. The suites and benches
// run them on arrays through tests/kernels/batch_kernels.h.)
#pragma once
#include "coray/coray.h"
#include "accel/query_kernels.h"
#include "image/tonemap_kernels.h"
#include "render/adaptive_kernels.h"
#include "render/render_kernels.h"

namespace coray {

struct IsaKernels {
  CorayIsa isa;
  const char* isa_name;  // "scalar", "sse4", "avx2", "avx512"
  int native_width;      // 1, 4, 8, 16
  const QueryKernels* query;
  const RenderKernels* render;
  const AdaptiveKernels* adaptive;
  const TonemapKernels* tonemap;
};

// The table of `isa`, or null when the CPU does not run it (or isa is not an ISA).
const IsaKernels* isa_kernels(CorayIsa isa);

}  // namespace coray
