// The tile pass of the rasterized visibility map (visibility_raster.h has the method):
// the triangles of the tile's bin drawn into its grid with a depth test, W samples of
// a grid row at a time. Instantiated through the adaptive kernels
// (adaptive_kernels_<isa>.cpp).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "render/camera_frame.h"
#include "render/visibility_grid.h"
#include "render/visibility_raster.h"
#include "simd/simd.h"

CORAY_ISA_BEGIN

// Fills inst, prim and t of `grid` (its samples placed for `rect`, a framebuffer tile
// of the image `raster` was built for) from the raster's triangles.
template <int W>
inline void raster_visibility_grid(const VisibilityRaster& raster, const CameraFrame& cam, const TileRect& rect,
                                   VisibilityGrid& g) {
  using V = vfloat<W>;
  using I = vint<W>;
  static_assert(W <= int(VisibilityGrid::kPadding), "the grid's padding covers one packet");
  const int S = g.factor;
  const std::size_t n = g.size();
  // While drawing, t holds the reciprocal depth q (0: nothing yet; see visibility_raster.h).
  std::fill(g.t.begin(), g.t.end(), 0.0f);
  std::fill(g.inst.begin(), g.inst.end(), -1);
  std::fill(g.prim.begin(), g.prim.end(), 0);
  const float* xs = g.x.data();
  const float* ys = g.y.data();
  float* depth = g.t.data();
  int32_t* inst = g.inst.data();
  int32_t* prim = g.prim.data();

  const int bin = raster.bin_of(rect.x0, rect.y0);
  const float scale = float(S);
  for (uint32_t b = raster.bin_start[std::size_t(bin)]; b < raster.bin_start[std::size_t(bin) + 1]; ++b) {
    const RasterTriangle& tri = raster.triangles[raster.bin_triangles[b]];
    // Grid columns i hold tile-relative x in ((i - 1) / S, i / S) (visibility_grid.h).
    const int i0 = std::max(0, int(std::floor((tri.x0 - float(rect.x0)) * scale)) + 1);
    const int i1 = std::min(g.width - 1, int(std::floor((tri.x1 - float(rect.x0)) * scale)) + 1);
    const int j0 = std::max(0, int(std::floor((tri.y0 - float(rect.y0)) * scale)) + 1);
    const int j1 = std::min(g.height - 1, int(std::floor((tri.y1 - float(rect.y0)) * scale)) + 1);
    if (i0 > i1 || j0 > j1) continue;
    // The functions about the tile's origin, moved there in double.
    const double dx = rect.x0, dy = rect.y0;
    auto at_tile = [&](float a, float b, double c) { return float(c + double(a) * dx + double(b) * dy); };
    const V ea0(tri.ea[0]), ea1(tri.ea[1]), ea2(tri.ea[2]);
    const V eb0(tri.eb[0]), eb1(tri.eb[1]), eb2(tri.eb[2]);
    const V ec0(at_tile(tri.ea[0], tri.eb[0], tri.ec[0])), ec1(at_tile(tri.ea[1], tri.eb[1], tri.ec[1])),
        ec2(at_tile(tri.ea[2], tri.eb[2], tri.ec[2]));
    const V qa(tri.qa), qb(tri.qb), qc(at_tile(tri.qa, tri.qb, tri.qc));
    const vmask<W> tl0((tri.top_left & 1u) != 0), tl1((tri.top_left & 2u) != 0), tl2((tri.top_left & 4u) != 0);
    const I tri_inst(tri.inst), tri_prim(tri.prim);
    for (int j = j0; j <= j1; ++j) {
      const std::size_t row = std::size_t(j) * std::size_t(g.width);
      for (int i = i0; i <= i1; i += W) {
        const std::size_t k = row + std::size_t(i);
        const int lanes = std::min(W, i1 - i + 1);
        const vmask<W> span = vmask<W>::from_bits(lanes >= 32 ? 0xffffffffu : (1u << lanes) - 1u);
        const V x = V::loadu(xs + k), y = V::loadu(ys + k);
        const V e0 = madd(ea0, x, madd(eb0, y, ec0));
        const V e1 = madd(ea1, x, madd(eb1, y, ec1));
        const V e2 = madd(ea2, x, madd(eb2, y, ec2));
        const V zero(0.0f);
        vmask<W> in = span & ((e0 > zero) | (tl0 & (e0 == zero)));
        in &= (e1 > zero) | (tl1 & (e1 == zero));
        in &= (e2 > zero) | (tl2 & (e2 == zero));
        if (none(in)) continue;
        const V q = madd(qa, x, madd(qb, y, qc));
        const V old = V::loadu(depth + k);
        const vmask<W> nearer = in & (q > old);
        if (none(nearer)) continue;
        storeu(depth + k, select(nearer, q, old));
        storeu(inst + k, select(nearer, tri_inst, I::loadu(inst + k)));
        storeu(prim + k, select(nearer, tri_prim, I::loadu(prim + k)));
      }
    }
  }

  // t = |d| / q, with d the camera direction through the sample as the tracer makes
  // it; +inf where nothing was drawn (the padding is finished too, harmlessly).
  const V sx_scale(2.0f / float(cam.width)), sy_scale(2.0f / float(cam.height));
  const V ox(float(rect.x0)), oy(float(rect.y0));
  for (std::size_t k = 0; k < n; k += W) {
    const V q = V::loadu(depth + k);
    const V ndc_x = msub(ox + V::loadu(xs + k), sx_scale, V(1.0f)) * V(cam.tan_half_width);
    const V ndc_y = nmadd(oy + V::loadu(ys + k), sy_scale, V(1.0f)) * V(cam.tan_half_height);
    const V len = sqrt(madd(ndc_x, ndc_x, madd(ndc_y, ndc_y, V(1.0f))));
    storeu(depth + k, select(q > V(0.0f), len / q, V::pos_inf()));
  }
}

CORAY_ISA_END
