// Trilinear texture lookups for packets of W lanes (templates on W, for the ISA
// translation units: the render kernels' shading, render/integrator_impl.h).
//
// A lookup takes (u, v) in texture space ([0, 1) covers the texture once; v = 0 is the
// top row) and the footprint: the width of the lane's pixel footprint measured in
// level-0 texels (e.g. for a ray cone, the cone width at the hit divided by the world
// size of one texel; anisotropic footprints: pass the larger axis, as OpenGL does).
//   level = clamp(fast_log2(footprint), 0, level_count - 1)
// fast_log2 (simd/fast_math.h) reads the exponent bits plus a polynomial: exact at
// powers of two (footprint 2^k -> level k exactly, tested), abs error <= 5e-7 on
// [1/2, 2] and <= 9.4e-6 anywhere, far below what a lookup can resolve. Footprints <= 1
// (magnification), 0, NaN give level 0; +inf gives the last (1 x 1) level.
// The colour is bilinear in levels floor(level) and floor(level) + 1, then linear
// between them by frac(level); lanes with frac = 0 read one level only (when every
// lane of the packet does, the second level is skipped: the result is the same bits).
// Texel centres are at (i + 1/2) / size. Wrap: repeat tiles, clamp extends the border
// texels; per axis. Non-finite u or v read as 0. RGBA come from four gathers per
// texel; the texels are linear (sRGB colour maps are decoded when the pyramid is
// built, see mip_pyramid.h), so no decoding happens here.
//
// Within one translation unit every W gives the same bits as W = 1 (all operations
// are lane-wise); between ISAs results may differ in the last bits (FMA or not).
#pragma once
#include "simd/fast_math.h"
#include "simd/simd.h"
#include "texture/mip_pyramid.h"

CORAY_ISA_BEGIN

template <int W>
struct RGBA {
  vfloat<W> r, g, b, a;
};

// The continuous mip level of a footprint in level-0 texels (see the file comment).
template <int W>
CORAY_SIMD_INLINE vfloat<W> mip_level_from_footprint(const vfloat<W>& footprint, int level_count) {
  // max(NaN, 0) is 0 for every width (the second operand wins on unordered).
  const vfloat<W> level = max(fast_log2(footprint), vfloat<W>(0.0f));
  return min(level, vfloat<W>(float(level_count - 1)));
}

namespace texture_detail {

// Texel-space coordinate of a normalized one: the two neighbours i0, i1 (already
// wrapped into [0, size)) and the weight of i1.
template <int W>
CORAY_SIMD_INLINE void wrap_axis(WrapMode mode, const vfloat<W>& s, const vint<W>& size, vint<W>& i0, vint<W>& i1,
                                 vfloat<W>& frac) {
  vfloat<W> n;
  if (mode == WrapMode::kRepeat)
    n = s - floor(s);  // [0, 1]
  else
    n = min(max(s, vfloat<W>(0.0f)), vfloat<W>(1.0f));
  const vfloat<W> x = msub(n, toFloat(size), vfloat<W>(0.5f));  // [-1/2, size - 1/2]
  const vfloat<W> xf = floor(x);
  frac = x - xf;
  i0 = toInt(xf);  // [-1, size - 1]
  i1 = i0 + vint<W>(1);
  if (mode == WrapMode::kRepeat) {
    i0 = select(i0 < vint<W>(0), i0 + size, i0);
    i1 = select(i1 >= size, i1 - size, i1);
  } else {
    i0 = max(i0, vint<W>(0));
    i1 = min(i1, size - vint<W>(1));
  }
}

template <int W>
CORAY_SIMD_INLINE vfloat<W> lerp(const vfloat<W>& t, const vfloat<W>& a, const vfloat<W>& b) {
  return madd(t, b - a, a);
}

template <int W>
CORAY_SIMD_INLINE RGBA<W> fetch(const float* texels, const vint<W>& texel) {
  const vint<W> i = texel << 2;
  return RGBA<W>{gather(texels, i), gather(texels + 1, i), gather(texels + 2, i), gather(texels + 3, i)};
}

template <int W>
CORAY_SIMD_INLINE RGBA<W> lerp(const vfloat<W>& t, const RGBA<W>& a, const RGBA<W>& b) {
  return RGBA<W>{lerp(t, a.r, b.r), lerp(t, a.g, b.g), lerp(t, a.b, b.b), lerp(t, a.a, b.a)};
}

}  // namespace texture_detail

// Bilinear lookup in one level per lane (level: in [0, level_count)).
template <int W>
CORAY_SIMD_INLINE RGBA<W> sample_bilinear(const MipView& tex, WrapMode wrap_u, WrapMode wrap_v, const vint<W>& level,
                                          const vfloat<W>& u, const vfloat<W>& v) {
  using namespace texture_detail;
  const vint<W> width = gather(tex.width, level);
  const vint<W> height = gather(tex.height, level);
  const vint<W> offset = gather(tex.texel_offset, level);
  vint<W> x0, x1, y0, y1;
  vfloat<W> fx, fy;
  wrap_axis(wrap_u, u, width, x0, x1, fx);
  wrap_axis(wrap_v, v, height, y0, y1, fy);
  const vint<W> row0 = offset + y0 * width, row1 = offset + y1 * width;
  const RGBA<W> top = lerp(fx, fetch<W>(tex.texels, row0 + x0), fetch<W>(tex.texels, row0 + x1));
  const RGBA<W> bottom = lerp(fx, fetch<W>(tex.texels, row1 + x0), fetch<W>(tex.texels, row1 + x1));
  return lerp(fy, top, bottom);
}

// Trilinear lookup of W lanes (see the file comment). Every lane is computed; mask
// the result where lanes are inactive (any finite inputs are safe to pass there).
template <int W>
CORAY_SIMD_INLINE RGBA<W> sample_trilinear(const MipView& tex, WrapMode wrap_u, WrapMode wrap_v, const vfloat<W>& u_in,
                                           const vfloat<W>& v_in, const vfloat<W>& footprint) {
  const vfloat<W> u = select(isfinite(u_in), u_in, vfloat<W>(0.0f));
  const vfloat<W> v = select(isfinite(v_in), v_in, vfloat<W>(0.0f));
  const vfloat<W> level = mip_level_from_footprint(footprint, tex.level_count);
  const vfloat<W> level_floor = floor(level);
  const vfloat<W> t = level - level_floor;
  const vint<W> l0 = toInt(level_floor);
  const RGBA<W> c0 = sample_bilinear<W>(tex, wrap_u, wrap_v, l0, u, v);
  if (none(t > vfloat<W>(0.0f))) return c0;
  const vint<W> l1 = min(l0 + vint<W>(1), vint<W>(tex.level_count - 1));
  const RGBA<W> c1 = sample_bilinear<W>(tex, wrap_u, wrap_v, l1, u, v);
  return texture_detail::lerp(t, c0, c1);
}

CORAY_ISA_END
