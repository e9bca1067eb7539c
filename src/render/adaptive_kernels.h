// The table of adaptive anti-aliasing tile kernels of one ISA
// (adaptive_kernels_isa.cpp, only instantiations of adaptive_kernels_impl.h). The renderer sends the tiles of an adaptive AA mode here.
#pragma once
#include <cstdint>

#include "render/render_kernels.h"
#include "render/visibility_grid.h"

namespace coray {

// What an adaptive tile did beyond the shading counters.
struct AdaptiveTileCounters {
  TileCounters shading;             // primary = shaded camera rays (corners, E..H, zigzags, AOV centres)
  uint64_t visibility_rays = 0;     // samples of the visibility map (id-only rays when traced)
  uint64_t refined_pixels = 0;      // pixels that went past level 1
};

using AdaptiveTileFn = void (*)(const TileJob& job, AdaptiveTileCounters& counters);
// Fills a tile's visibility grid (samples placed, visibility_grid.h): rasterized from
// `raster` when it is given, else traced; returns the samples (see
// visibility_map_impl.h). The tile kernels run it first; tests and benches call it
// alone.
using VisibilityFillFn = uint64_t (*)(const SceneAccel& scene, const CameraFrame& camera,
                                      const VisibilityRaster* raster, const TileRect& rect, VisibilityGrid& grid);

struct AdaptiveKernels {
  const char* isa_name;
  // tile[k]: packets of 1, 4, 8, 16 lanes (k = 0..3); null where the ISA lacks it.
  AdaptiveTileFn tile[4];
  VisibilityFillFn visibility_fill[4];  // the same widths
};

const AdaptiveKernels* adaptive_kernels_scalar();
const AdaptiveKernels* adaptive_kernels_sse4();
const AdaptiveKernels* adaptive_kernels_avx2();
const AdaptiveKernels* adaptive_kernels_avx512();

// The table for an ISA the CPU runs, else null.
}  // namespace coray
