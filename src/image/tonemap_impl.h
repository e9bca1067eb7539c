// Tone-mapping kernels, templates on the packet width W (see tonemap.h for the maths
// and tonemap_kernels.h for the table). Included only by tonemap_kernels_isa.cpp, each of
// which instantiates make_tonemap_kernels<W> inside its ISA namespace.
//
// Layout: pixels are interleaved RGBA.
//   Statistics: each 4x4 block is summed channel by channel straight from the
//   interleaved rows (lane j of a packet is channel j % 4: no reshuffling), then
//   weighted by the Rec.709 luminance weights (alpha weight 0) and reduced once per
//   block. Sanitising is max(v, 0) per value (NaN -> 0); a block whose weighted sum
//   could hide a value above kMaxInput or +inf (sum >= kBlockSafeSum, or NaN from an
//   infinite alpha) is summed again pixel by pixel with the full sanitise rule.
//   Mapping: a row is taken W pixels at a time, split into channel packets in
//   registers (simd/transpose.h: four loads and eight in-lane shuffles; lane j holds
//   pixel rgba_lane_pixel<W>(j) of the group), mapped, and written back (rgba8: one
//   packed uint32 per pixel; float: transposed back). sRGB rgba8 without dither ends
//   in table lookups, which the vector units cannot do cheaply on Zen 1 (a hardware
//   gather measured 2.6 ns per 8 lanes, about 1 ns a pixel for the three channels;
//   evaluating the curve in SIMD, with an exponent-indexed scale and a polynomial,
//   measured 4 ns a pixel for the whole pass): the packets leave each code's table
//   index in the low bits of a float (round-to-nearest by adding 2^23, no conversion
//   instruction), and a scalar loop looks the codes up and packs the pixels. The loop
//   is software-pipelined: group k's vector maths is issued next to group k - 1's
//   lookups, so the out-of-order core runs the two on its separate vector and
//   integer/load units at the same time.
//   The image is read once per pass and written once.
#pragma once

#include <algorithm>
#include <cstring>

#include "image/tonemap_kernels.h"
#include "simd/fast_math.h"
#include "simd/simd.h"
#include "simd/transpose.h"

CORAY_ISA_BEGIN

namespace tonemap_detail {

// A block's weighted luminance sum below this proves that none of its r, g, b values
// exceeds kMaxInput (each is <= sum / 0.0722 < 9.7e29), so max(v, 0) alone is the
// sanitise rule there; larger sums (and NaN, inf) take the exact per-pixel path.
constexpr float kBlockSafeSum = 7.0e28f;
// The smallest Reinhard scale whose luminance weights are normal floats
// (0.0722 * scale >= FLT_MIN = 1.18e-38), with room to spare.
constexpr float kMinTestedScale = 1.0e-36f;

// NaN, negatives -> 0; > kMaxInput -> kMaxInput; +inf in any colour channel -> the
// pixel becomes kMaxInput grey (white). max(x, 0) returns 0 for NaN x (second operand).
// The clamp and the +inf test run only where some channel reached kMaxInput.
template <int W>
CORAY_SIMD_INLINE void sanitize(vfloat<W>& r, vfloat<W>& g, vfloat<W>& b) {
  using F = vfloat<W>;
  r = max(r, F::zero());
  g = max(g, F::zero());
  b = max(b, F::zero());
  if (any(max(r, max(g, b)) >= F(kMaxInput))) {
    const vmask<W> inf = (r == F::pos_inf()) | (g == F::pos_inf()) | (b == F::pos_inf());
    r = select(inf, F(kMaxInput), min(r, F(kMaxInput)));
    g = select(inf, F(kMaxInput), min(g, F(kMaxInput)));
    b = select(inf, F(kMaxInput), min(b, F(kMaxInput)));
  }
}

// Rec.709 / sRGB primaries: Y = 0.2126 R + 0.7152 G + 0.0722 B.
template <int W>
CORAY_SIMD_INLINE vfloat<W> luminance(const vfloat<W>& r, const vfloat<W>& g, const vfloat<W>& b) {
  return madd(vfloat<W>(0.2126f), r, madd(vfloat<W>(0.7152f), g, vfloat<W>(0.0722f) * b));
}

// v in [0, 1] -> encoded value in [0, 1] (fast_pow; the float output and dithering).
template <int W, TonemapEncoding kEnc>
CORAY_SIMD_INLINE vfloat<W> encode(const vfloat<W>& v, float inv_gamma) {
  using F = vfloat<W>;
  if constexpr (kEnc == TonemapEncoding::kLinear) {
    return v;
  } else if constexpr (kEnc == TonemapEncoding::kGamma) {
    return min(fast_exp2(fast_log2(v) * F(inv_gamma)), F::one());
  } else {
    // IEC 61966-2-1: 12.92 v for v <= 0.0031308, else 1.055 v^(1/2.4) - 0.055.
    const F p = msub(F(1.055f), fast_exp2(fast_log2(v) * F(1.0f / 2.4f)), F(0.055f));
    return min(select(v <= F(0.0031308f), v * F(12.92f), p), F::one());
  }
}

// One group of W pixels: sanitises r, g, b in place and returns the operator's
// per-pixel factor times `unit`, s * unit, so that the display value of a channel c is
// min(c * s, 1) (unit = 1) or the table index is taken from c * s * (size - 1).
template <int W, TonemapOperator kOp>
CORAY_SIMD_INLINE vfloat<W> operator_scale(vfloat<W>& r, vfloat<W>& g, vfloat<W>& b, const TonemapMapParams& p,
                                           float unit) {
  using F = vfloat<W>;
  if constexpr (kOp == TonemapOperator::kReinhard) {
    // L_d / L = scale * (1 + L_s / L_w^2) / (1 + L_s): no division by L, every factor
    // finite (scale <= 1e12, inv_white2 <= 1e6, L_s <= kMaxInput, the ratio <= 1e6;
    // (scale * unit) / (1 + L_s) <= 1e16 is formed first, the numerator <= 1e36 is
    // multiplied last). L_s = scale * Y with the scale folded into the weights. A true
    // division, correctly rounded: with the reciprocal estimate plus a Newton step
    // (three dependent instructions) instead, the sRGB table path was 3% (AVX2) and 14%
    // (SSE4) slower on Zen 1, where one division per packet is far below the divider's
    // throughput limit.
    // Sanitising tests L_s instead of the channels (two instructions fewer, 3% on
    // AVX2): a channel >= kMaxInput (or +inf) makes L_s >= 0.0722 * kMaxInput * scale,
    // 3% above kBlockSafeSum * scale (both may round to +inf, which compares equal), so
    // below that max(v, 0) is the whole rule. The weights must be normal floats for
    // that margin to hold: a scale below kMinTestedScale (key / L_avg; only an L_avg
    // given by the caller can be that large) takes the full rule for every packet.
    r = max(r, F::zero());
    g = max(g, F::zero());
    b = max(b, F::zero());
    const F wr(p.scale * 0.2126f), wg(p.scale * 0.7152f), wb(p.scale * 0.0722f);
    F ls = madd(wr, r, madd(wg, g, wb * b));
    if (!(p.scale >= kMinTestedScale) || any(ls >= F(p.scale * kBlockSafeSum))) {
      sanitize(r, g, b);
      ls = madd(wr, r, madd(wg, g, wb * b));
    }
    ls = min(ls, F(kMaxInput));
    return madd(ls, F(p.inv_white2), F::one()) * (F(p.scale * unit) / (ls + F::one()));
  } else if constexpr (kOp == TonemapOperator::kExposure) {
    sanitize(r, g, b);
    return F(p.scale * unit);
  } else {
    sanitize(r, g, b);
    return F(unit);
  }
}

// Sanitise, operator, clamp to [0, 1]: linear display values, not yet encoded.
template <int W, TonemapOperator kOp>
CORAY_SIMD_INLINE void map_linear(vfloat<W>& r, vfloat<W>& g, vfloat<W>& b, vfloat<W>& a,
                                  const TonemapMapParams& p) {
  using F = vfloat<W>;
  const F s = operator_scale<W, kOp>(r, g, b, p, 1.0f);
  r = min(r * s, F::one());  // products of finite non-negatives: >= 0, maybe +inf, no NaN
  g = min(g * s, F::one());
  b = min(b * s, F::one());
  a = min(max(a, F::zero()), F::one());
}

// Dither offset in [-0.5, 0.5) code values from a hash of (x, y).
template <int W>
CORAY_SIMD_INLINE vfloat<W> dither_offset(const vint<W>& x, int y) {
  using I = vint<W>;
  I h = (x * I(static_cast<int32_t>(0x9E3779B1u))) ^ I(static_cast<int32_t>(uint32_t(y) * 0x85EBCA77u));
  h = h ^ srl(h, 15);
  h = h * I(static_cast<int32_t>(0x2C1B3C6Du));
  h = h ^ srl(h, 12);
  h = h * I(static_cast<int32_t>(0x297A2D39u));
  h = h ^ srl(h, 15);
  return madd(toFloat(srl(h, 8)), vfloat<W>(1.0f / 16777216.0f), vfloat<W>(-0.5f));
}

template <int W>
CORAY_SIMD_INLINE vint<W> quantize(const vfloat<W>& v, const vfloat<W>& offset) {
  // v in [0, 1]; round to nearest: trunc(v * 255 + 0.5 + offset), clamped to [0, 255].
  const vint<W> q = toInt(max(madd(v, vfloat<W>(255.0f), vfloat<W>(0.5f) + offset), vfloat<W>::zero()));
  return min(q, vint<W>(255));
}
// v in [0, 1] (no offset): the same rounding without the clamps.
template <int W>
CORAY_SIMD_INLINE vint<W> quantize(const vfloat<W>& v) {
  return toInt(madd(v, vfloat<W>(255.0f), vfloat<W>(0.5f)));
}

// Pixel groups: W consecutive pixels of a row, the last group of a row possibly short
// (n < W pixels; the rest of the packets is zero and never written).
template <int W>
CORAY_SIMD_INLINE void load_group(const float* src, int n, vfloat<W>& r, vfloat<W>& g, vfloat<W>& b,
                                  vfloat<W>& a) {
  if (n == W) return load_rgba(src, r, g, b, a);
  alignas(64) float pad[4 * W] = {};
  std::memcpy(pad, src, 4 * sizeof(float) * std::size_t(n));
  load_rgba(pad, r, g, b, a);
}
template <int W>
CORAY_SIMD_INLINE void store_group(float* dst, int n, const vfloat<W>& r, const vfloat<W>& g, const vfloat<W>& b,
                                   const vfloat<W>& a) {
  if (n == W) return store_rgba(dst, r, g, b, a);
  alignas(64) float pad[4 * W];
  store_rgba(pad, r, g, b, a);
  std::memcpy(dst, pad, 4 * sizeof(float) * std::size_t(n));
}
// n packed pixels (little-endian R, G, B, A) in pixel order to dst.
template <int W>
CORAY_SIMD_INLINE void store_packed(const vint<W>& pixels, int n, uint8_t* dst) {
  if (n == W) return storeu(reinterpret_cast<int32_t*>(dst), pixels);
  alignas(64) int32_t pad[W];
  store(pad, pixels);
  std::memcpy(dst, pad, 4 * std::size_t(n));
}

// x + 2^23 for x in [0, 2^23) is a float whose low mantissa bits are x rounded to the
// nearest integer (ties to even): the rounding and the float -> int conversion in one
// add (or in the fused multiply-add that computes x), where a conversion instruction
// costs twice an add on the CPUs measured.
constexpr float kRoundMagic = 8388608.0f;

// One group's codes as the sRGB table path leaves them: lanes of r, g and b hold the
// table index in their low 16 bits, lanes of a the alpha code already in the top byte
// (one vector shift for W lanes instead of a scalar shift per pixel).
template <int W>
struct alignas(64) TableCodes {
  int32_t r[W], g[W], b[W], a[W];
};

// Sanitise, operator, index: index = round-to-nearest(min(c * s, 1) * (size - 1)),
// computed as min(c * s_index + 2^23, 2^23 + size - 1) with s_index = s * (size - 1)
// (c * s_index may be +inf, never NaN). Alpha: round(clamp(a, 0, 1) * 255) << 24,
// NaN -> 0; a * 255 is half-way between integers only at a = 0.5, where ties to even
// and ties up both give 128, so this is the documented rounding.
template <int W, TonemapOperator kOp>
CORAY_SIMD_INLINE void table_codes(const float* src, int n, const TonemapMapParams& p, TableCodes<W>& out) {
  using F = vfloat<W>;
  F r, g, b, a;
  load_group(src, n, r, g, b, a);
  const F s_index = operator_scale<W, kOp>(r, g, b, p, float(kSrgb8TableSize - 1));
  const F magic(kRoundMagic), last(kRoundMagic + float(kSrgb8TableSize - 1));
  store(out.r, asInt(min(madd(r, s_index, magic), last)));
  store(out.g, asInt(min(madd(g, s_index, magic), last)));
  store(out.b, asInt(min(madd(b, s_index, magic), last)));
  store(out.a, asInt(madd(min(max(a, F::zero()), F::one()), F(255.0f), magic)) << 24);
}

// Lane j of codes -> the packed pixel rgba_lane_pixel<W>(j) at dst, for the lanes whose
// pixel is < n. Plain scalar code on purpose: it runs on the integer and load units
// while the vector units work on the next group.
template <int W, bool kFull>
CORAY_SIMD_INLINE void lookup_codes(const uint8_t* __restrict table, const TableCodes<W>& c, int n,
                                    uint8_t* __restrict dst) {
  for (int j = 0; j < W; ++j) {
    const int px = rgba_lane_pixel<W>(j);
    if (!kFull && px >= n) continue;
    const uint32_t v = uint32_t(table[uint16_t(c.r[j])]) | (uint32_t(table[uint16_t(c.g[j])]) << 8) |
                       (uint32_t(table[uint16_t(c.b[j])]) << 16) | uint32_t(c.a[j]);
    std::memcpy(dst + 4 * std::size_t(px), &v, 4);
  }
}

// GCC's SLP vectorizer turns the shifts and ors of lookup_codes back into vector
// instructions (inserts, zero-extensions, a cross-lane permute), which compete with the
// vector part and measured slower; the vector part is written with explicit packets
// and loses nothing without it.
#if defined(__GNUC__) && !defined(__clang__)
#define CORAY_TONEMAP_NO_SLP __attribute__((optimize("no-tree-slp-vectorize")))
#else
#define CORAY_TONEMAP_NO_SLP
#endif

// sRGB rgba8 through the table (see the file comment for the pipeline).
template <int W, TonemapOperator kOp>
CORAY_TONEMAP_NO_SLP void map_rgba8_rows_srgb_table(const RgbaImageView& image, int y0, int y1,
                                                    const TonemapMapParams& params, uint8_t* dst,
                                                    std::size_t dst_stride) {
  // A local copy: the byte stores to dst could alias the caller's parameters, which
  // would make the compiler reload them for every group.
  const TonemapMapParams p = params;
  const uint8_t* __restrict table = p.srgb8_codes;
  TableCodes<W> codes[2];
  const int groups = image.width / W, rest = image.width - groups * W;
  for (int y = y0; y < y1; ++y) {
    const float* row = image.pixels + std::size_t(y) * image.row_stride;
    uint8_t* out = dst + std::size_t(y) * dst_stride;
    // Group k's vector maths, then group k - 1's lookups (their codes were stored one
    // step earlier, so they do not wait for the maths in flight): 1.6x faster than
    // looking each group up right after its maths (measured on Zen 1, in cache).
    for (int k = 0; k < groups; ++k) {
      table_codes<W, kOp>(row + 4 * std::size_t(W) * k, W, p, codes[k & 1]);
      if (k > 0) lookup_codes<W, true>(table, codes[(k - 1) & 1], W, out + 4 * std::size_t(W) * (k - 1));
    }
    if (groups > 0) lookup_codes<W, true>(table, codes[(groups - 1) & 1], W, out + 4 * std::size_t(W) * (groups - 1));
    if (rest > 0) {
      table_codes<W, kOp>(row + 4 * std::size_t(W) * groups, rest, p, codes[0]);
      lookup_codes<W, false>(table, codes[0], rest, out + 4 * std::size_t(W) * groups);
    }
  }
}

// rgba8 through fast_pow (gamma, linear, and sRGB with dithering).
template <int W, TonemapOperator kOp, TonemapEncoding kEnc>
void map_rgba8_rows(const RgbaImageView& image, int y0, int y1, const TonemapMapParams& p, uint8_t* dst,
                    std::size_t dst_stride) {
  using F = vfloat<W>;
  const vint<W> lane_x = rgba_lane_pixels<W>();
  for (int y = y0; y < y1; ++y) {
    const float* row = image.pixels + std::size_t(y) * image.row_stride;
    uint8_t* out = dst + std::size_t(y) * dst_stride;
    for (int x0 = 0; x0 < image.width; x0 += W) {
      const int n = std::min(W, image.width - x0);
      F r, g, b, a;
      load_group(row + 4 * std::size_t(x0), n, r, g, b, a);
      map_linear<W, kOp>(r, g, b, a, p);
      r = encode<W, kEnc>(r, p.inv_gamma);
      g = encode<W, kEnc>(g, p.inv_gamma);
      b = encode<W, kEnc>(b, p.inv_gamma);
      F offset = F::zero();
      if (p.dither) offset = dither_offset<W>(vint<W>(x0) + lane_x, y);
      const vint<W> q =
          quantize(r, offset) | (quantize(g, offset) << 8) | (quantize(b, offset) << 16) | (quantize(a) << 24);
      store_packed(rgba_pixel_order(q), n, out + 4 * std::size_t(x0));
    }
  }
}

template <int W, TonemapOperator kOp, TonemapEncoding kEnc>
void map_float_rows(const RgbaImageView& image, int y0, int y1, const TonemapMapParams& p, float* dst,
                    std::size_t dst_stride) {
  using F = vfloat<W>;
  for (int y = y0; y < y1; ++y) {
    const float* row = image.pixels + std::size_t(y) * image.row_stride;
    float* out = dst + std::size_t(y) * dst_stride;
    for (int x0 = 0; x0 < image.width; x0 += W) {
      const int n = std::min(W, image.width - x0);
      F r, g, b, a;
      load_group(row + 4 * std::size_t(x0), n, r, g, b, a);  // read before the write: dst may be the source
      map_linear<W, kOp>(r, g, b, a, p);
      store_group(out + 4 * std::size_t(x0), n, encode<W, kEnc>(r, p.inv_gamma), encode<W, kEnc>(g, p.inv_gamma),
                  encode<W, kEnc>(b, p.inv_gamma), a);
    }
  }
}

// Runtime (operator, encoding) -> the specialised row loop (kTableW: the width of the
// sRGB table path, W that of the others).
template <int W, int kTableW, TonemapOperator kOp>
void map_rgba8_op(const RgbaImageView& im, int y0, int y1, const TonemapMapParams& p, uint8_t* dst, std::size_t s) {
  switch (p.encoding) {
    case TonemapEncoding::kSrgb:
      if (!p.dither && p.srgb8_codes) return map_rgba8_rows_srgb_table<kTableW, kOp>(im, y0, y1, p, dst, s);
      return map_rgba8_rows<W, kOp, TonemapEncoding::kSrgb>(im, y0, y1, p, dst, s);
    case TonemapEncoding::kGamma: return map_rgba8_rows<W, kOp, TonemapEncoding::kGamma>(im, y0, y1, p, dst, s);
    case TonemapEncoding::kLinear: return map_rgba8_rows<W, kOp, TonemapEncoding::kLinear>(im, y0, y1, p, dst, s);
  }
}
template <int W, int kTableW>
void map_rgba8(const RgbaImageView& im, int y0, int y1, const TonemapMapParams& p, uint8_t* dst, std::size_t s) {
  switch (p.op) {
    case TonemapOperator::kReinhard: return map_rgba8_op<W, kTableW, TonemapOperator::kReinhard>(im, y0, y1, p, dst, s);
    case TonemapOperator::kExposure: return map_rgba8_op<W, kTableW, TonemapOperator::kExposure>(im, y0, y1, p, dst, s);
    case TonemapOperator::kClamp: return map_rgba8_op<W, kTableW, TonemapOperator::kClamp>(im, y0, y1, p, dst, s);
  }
}
template <int W, TonemapOperator kOp>
void map_float_op(const RgbaImageView& im, int y0, int y1, const TonemapMapParams& p, float* dst, std::size_t s) {
  switch (p.encoding) {
    case TonemapEncoding::kSrgb: return map_float_rows<W, kOp, TonemapEncoding::kSrgb>(im, y0, y1, p, dst, s);
    case TonemapEncoding::kGamma: return map_float_rows<W, kOp, TonemapEncoding::kGamma>(im, y0, y1, p, dst, s);
    case TonemapEncoding::kLinear: return map_float_rows<W, kOp, TonemapEncoding::kLinear>(im, y0, y1, p, dst, s);
  }
}
template <int W>
void map_float(const RgbaImageView& im, int y0, int y1, const TonemapMapParams& p, float* dst, std::size_t s) {
  switch (p.op) {
    case TonemapOperator::kReinhard: return map_float_op<W, TonemapOperator::kReinhard>(im, y0, y1, p, dst, s);
    case TonemapOperator::kExposure: return map_float_op<W, TonemapOperator::kExposure>(im, y0, y1, p, dst, s);
    case TonemapOperator::kClamp: return map_float_op<W, TonemapOperator::kClamp>(im, y0, y1, p, dst, s);
  }
}

// Luminance sum of the block of pixels [x0, x1) x rows, with the full sanitise rule.
inline float block_sum_exact(const float* const* rows, int nrows, int x0, int x1) {
  float sum = 0.0f;
  for (int y = 0; y < nrows; ++y)
    for (int x = x0; x < x1; ++x) {
      const float* px = rows[y] + 4 * std::size_t(x);
      vfloat<1> r(px[0]), g(px[1]), b(px[2]);
      sanitize(r, g, b);
      sum += luminance(r, g, b)[0];
    }
  return sum;
}

// One row of blocks, kRows image rows (kRows <= kLogAverageBlock), every block 4
// pixels wide: the channel sums of each block from the interleaved rows, weighted
// once. Returns nothing; writes the block sums (not yet divided) to sums[bx].
template <int W, int kRows>
void block_row_sums(const float* const* rows, int blocks, float* sums) {
  using F = vfloat<W>;
  constexpr int kFloats = 4 * kLogAverageBlock;  // one block row of one image row
  constexpr int kPackets = kFloats / W;
  static_assert(kFloats % W == 0, "a block's floats are whole packets");
  alignas(64) static constexpr float kWeights[kFloats] = {0.2126f, 0.7152f, 0.0722f, 0.0f, 0.2126f, 0.7152f,
                                                          0.0722f, 0.0f,    0.2126f, 0.7152f, 0.0722f, 0.0f,
                                                          0.2126f, 0.7152f, 0.0722f, 0.0f};
  F weight[kPackets];
  for (int k = 0; k < kPackets; ++k) weight[k] = F::load(kWeights + k * W);
  for (int bx = 0; bx < blocks; ++bx) {
    F acc[kPackets];
    for (int k = 0; k < kPackets; ++k) acc[k] = F::zero();
    for (int y = 0; y < kRows; ++y)
      for (int k = 0; k < kPackets; ++k)
        acc[k] += max(F::loadu(rows[y] + std::size_t(bx) * kFloats + k * W), F::zero());
    F t = acc[0] * weight[0];
    for (int k = 1; k < kPackets; ++k) t = madd(acc[k], weight[k], t);
    float sum = reduce_add(t);
    if (!(sum < kBlockSafeSum)) sum = block_sum_exact(rows, kRows, bx * kLogAverageBlock, (bx + 1) * kLogAverageBlock);
    sums[bx] = sum;
  }
}

template <int W>
void reduce_blocks(const RgbaImageView& image, int by0, int by1, float* out) {
  constexpr int B = kLogAverageBlock;
  const int bx_count = (image.width + B - 1) / B;
  const int full_blocks = image.width / B;
  for (int by = by0; by < by1; ++by) {
    const int y0 = by * B, nrows = std::min(B, image.height - y0);
    const float* rows[B];
    for (int y = 0; y < nrows; ++y) rows[y] = image.pixels + std::size_t(y0 + y) * image.row_stride;
    float* o = out + std::size_t(by - by0) * bx_count;
    switch (nrows) {
      case 4: block_row_sums<W, 4>(rows, full_blocks, o); break;
      case 3: block_row_sums<W, 3>(rows, full_blocks, o); break;
      case 2: block_row_sums<W, 2>(rows, full_blocks, o); break;
      default: block_row_sums<W, 1>(rows, full_blocks, o); break;
    }
    // Means: 1 / (4 * nrows) is exact for 1, 2 and 4 rows; 3 rows divide.
    const float count = float(B * nrows);
    if (nrows == 3) {
      for (int bx = 0; bx < full_blocks; ++bx) o[bx] /= count;
    } else {
      const float inv = 1.0f / count;
      for (int bx = 0; bx < full_blocks; ++bx) o[bx] *= inv;
    }
    if (full_blocks < bx_count) {
      const int x0 = full_blocks * B;
      o[full_blocks] = block_sum_exact(rows, nrows, x0, image.width) / (float(nrows) * float(image.width - x0));
    }
  }
}

template <int W>
void log_sum(const float* v, std::size_t n, float delta, double* sum_out, float* max_out) {
  using F = vfloat<W>;
  double sum = 0.0;
  F vmax = F::zero();
  std::size_t i = 0;
  // Float partial sums over at most 256 values per lane, then double.
  while (i + W <= n) {
    F acc = F::zero();
    const std::size_t end = std::min(n - (n - i) % W, i + std::size_t(256) * W);
    for (; i < end; i += W) {
      const F x = F::loadu(v + i);
      vmax = max(vmax, x);
      acc += fast_log2(x + F(delta));
    }
    sum += double(reduce_add(acc));
  }
  float m = reduce_max(vmax);
  for (; i < n; ++i) {
    const vfloat<1> x(v[i]);
    m = std::max(m, v[i]);
    sum += double(fast_log2(x + vfloat<1>(delta))[0]);
  }
  *sum_out = sum;
  *max_out = m;
}

}  // namespace tonemap_detail

template <int W>
TonemapKernels make_tonemap_kernels(const char* name) {
  // The mapping runs two native packets side by side (the pair types of simd.h) where
  // the ISA has them: its dependency chain per packet is long (sanitise, luminance,
  // division, encode, pack) and one packet at a time left the core waiting on it.
  // The sRGB table path runs 8 lanes on SSE4 (a pair) and AVX2 (native), 16 on
  // AVX-512 (native; not measured): there the scalar lookups of one group overlap the
  // vector maths of the next, and a wider group only made each step longer (measured
  // 3.6 against 2.7 ns per pixel on Zen 1 for 16 lanes on AVX2, 3.4 against 3.0 for 4
  // lanes on SSE4).
  constexpr int kMapWidth = W == 1 ? 1 : std::min(2 * W, kMaxWidth);
  constexpr int kTableWidth = W == 1 ? 1 : std::max(W, 8);
  TonemapKernels k;
  k.isa_name = name;
  k.width = W;
  k.reduce_blocks = &tonemap_detail::reduce_blocks<W>;
  k.log_sum = &tonemap_detail::log_sum<W>;
  k.map_rgba8 = &tonemap_detail::map_rgba8<kMapWidth, kTableWidth>;
  k.map_float = &tonemap_detail::map_float<kMapWidth>;
  return k;
}

CORAY_ISA_END
