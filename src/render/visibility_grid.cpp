#include "render/visibility_grid.h"

#include "math/sampling.h"

namespace coray {

void visibility_sample_offset(int px, int py, int a, int b, int S, uint32_t seed, float& ox, float& oy) {
  const uint32_t h = hash_combine(hash_combine(seed ^ 0x7f4a7c15u, uint32_t(px)), uint32_t(py));
  // A permutation of 0..S-1 for each column and row: i -> (i * m + k) mod S with m
  // coprime to S (S = 4 or 6: m = 1 or S - 1), k from the hash.
  auto perm = [&](uint32_t salt, int i) {
    const uint32_t r = hash32(h ^ salt);
    const int m = (r & 1u) ? 1 : S - 1;
    return (i * m + int((r >> 1) % uint32_t(S))) % S;
  };
  const int fx = perm(0x100u + uint32_t(a), b), fy = perm(0x200u + uint32_t(b), a);
  ox = (float(a) + (float(fx) + 0.5f) / float(S)) / float(S);
  oy = (float(b) + (float(fy) + 0.5f) / float(S)) / float(S);
}

void place_visibility_samples(const TileRect& rect, int S, uint32_t seed, VisibilityGrid& g) {
  g.factor = S;
  g.width = rect.width() * S + 2;
  g.height = rect.height() * S + 2;
  const std::size_t n = g.size() + VisibilityGrid::kPadding;
  g.x.assign(n, 0.0f);
  g.y.assign(n, 0.0f);
  g.inst.resize(n);
  g.prim.resize(n);
  g.t.resize(n);
  for (int j = 0; j < g.height; ++j)
    for (int i = 0; i < g.width; ++i) {
      const std::size_t k = std::size_t(j) * std::size_t(g.width) + std::size_t(i);
      const int px = visibility_grid_pixel(i, S), py = visibility_grid_pixel(j, S);
      float ox, oy;
      visibility_sample_offset(rect.x0 + px, rect.y0 + py, visibility_grid_cell(i, S), visibility_grid_cell(j, S), S,
                               seed, ox, oy);
      g.x[k] = float(px) + ox;
      g.y[k] = float(py) + oy;
    }
}

}  // namespace coray
