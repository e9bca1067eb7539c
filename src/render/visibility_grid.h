// The visibility grid of a tile (adaptive anti-aliasing, see adaptive_aa.h): where
// its samples lie, and what each sees. Plain data shared by both ways of filling it
// (id-only ray packets, visibility_map_impl.h; rasterization, visibility_raster.h)
// and by the reduction to discontinuity marks that follows either.
//
// The grid holds, for S x S sub-pixel samples per pixel (S = kVisibilityFactor*) plus
// a ring of one sample round the tile, the visible instance, triangle and distance.
// Grid sample (i, j) lies in cell (a, b) = ((i - 1) mod S, (j - 1) mod S) of pixel
// (x0 + (i - 1) div S, y0 + ...), at
//   x = (a + (pi_a(b) + 1/2) / S) / S,  y = (b + (rho_b(a) + 1/2) / S) / S
// inside the pixel: stratified on the S x S cells and N-rooks on S^2 rows and columns
// (pi, rho: permutations hashed from the pixel), so that a wire 0.1 pixel thin close to
// either axis crosses some sample of every pixel it runs through (sub-sample spacing
// 1/16 or 1/36 across it), and no fixed lattice direction misses a wire along its
// whole length. The ring (i or j = 0, or the last) belongs to the neighbouring tiles'
// pixels: positions depend on the pixel only, so both tiles see a border alike.
//
// Grid column i holds the samples with tile-relative x in ((i - 1) / S, i / S) (each
// sample lies strictly inside its cell), the ring included: i = floor(x S) + 1, and
// likewise for rows. The rasterizer uses this to turn a bounding box into grid ranges.
#pragma once
#include <cstdint>
#include <vector>

#include "texture/framebuffer.h"

namespace coray {

struct VisibilityGrid {
  // Every array holds kPadding entries past the last sample, so that a kernel's
  // W-wide loads and stores at the end of a row stay inside (W <= 16).
  static constexpr std::size_t kPadding = 16;
  int factor = 0;             // S, samples per pixel along each axis
  int width = 0, height = 0;  // samples, ring included: tile width * S + 2, ...
  std::vector<float> x, y;    // tile-relative sample positions, pixels
  std::vector<int32_t> inst;  // instance record index, -1: nothing (a miss)
  std::vector<int32_t> prim;  // compact triangle index (0 for a miss)
  std::vector<float> t;       // distance along the unit ray direction (+inf for a miss)
  std::size_t size() const { return std::size_t(width) * std::size_t(height); }
};

// Grid index -> tile-relative pixel (-1 or the tile size for the ring) and cell.
inline int visibility_grid_pixel(int i, int S) { return i == 0 ? -1 : (i - 1) / S; }
inline int visibility_grid_cell(int i, int S) { return i == 0 ? S - 1 : (i - 1) % S; }

// Offset inside pixel (px, py) of cell (a, b)'s sample (see the file comment).
void visibility_sample_offset(int px, int py, int a, int b, int S, uint32_t seed, float& ox, float& oy);

// Sizes the grid of `rect` for S and places its samples (x, y; the padding is 0);
// inst, prim and t are sized, to be filled by a tracer or a rasterizer.
void place_visibility_samples(const TileRect& rect, int S, uint32_t seed, VisibilityGrid& grid);

}  // namespace coray
