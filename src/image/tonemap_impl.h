// Tone-mapping kernels, templates on the packet width W (see tonemap.h for the maths
// and tonemap_kernels.h for the table). Included only by tonemap_<isa>.cpp, each of
// which instantiates make_tonemap_kernels<W> inside its ISA namespace.
//
// Layout: pixels are interleaved RGBA; each row is processed in chunks of kChunk
// pixels that are first split into four channel arrays in L1 (a plain strided copy
// that the compiler vectorises), then mapped W lanes at a time, then written back
// (rgba8: one packed uint32 per lane; float: re-interleaved). The image is read once
// per pass and written once.
#pragma once

#include <algorithm>
#include <cstring>
#include <vector>

#include "image/tonemap_kernels.h"
#include "simd/fast_math.h"
#include "simd/simd.h"

CORAY_ISA_BEGIN

namespace tonemap_detail {

constexpr int kChunk = 64;  // pixels per chunk; a multiple of every W

struct alignas(64) ChunkSoa {
  float r[kChunk], g[kChunk], b[kChunk], a[kChunk];
};

// Splits n <= kChunk pixels into channels; lanes [n, round_up(n, W)) are zeroed.
template <int W>
inline void split(const float* src, int n, ChunkSoa& c) {
  for (int i = 0; i < n; ++i) {
    c.r[i] = src[4 * i + 0];
    c.g[i] = src[4 * i + 1];
    c.b[i] = src[4 * i + 2];
    c.a[i] = src[4 * i + 3];
  }
  const int end = (n + W - 1) / W * W;
  for (int i = n; i < end; ++i) c.r[i] = c.g[i] = c.b[i] = c.a[i] = 0.0f;
}

// NaN, negatives -> 0; > kMaxInput -> kMaxInput; +inf in any colour channel -> the
// pixel becomes kMaxInput grey (white). max(x, 0) returns 0 for NaN x (second operand).
template <int W>
CORAY_SIMD_INLINE void sanitize(vfloat<W>& r, vfloat<W>& g, vfloat<W>& b) {
  using F = vfloat<W>;
  const vmask<W> inf = (r == F::pos_inf()) | (g == F::pos_inf()) | (b == F::pos_inf());
  r = min(max(r, F::zero()), F(kMaxInput));
  g = min(max(g, F::zero()), F(kMaxInput));
  b = min(max(b, F::zero()), F(kMaxInput));
  if (any(inf)) {
    r = select(inf, F(kMaxInput), r);
    g = select(inf, F(kMaxInput), g);
    b = select(inf, F(kMaxInput), b);
  }
}

// Rec.709 / sRGB primaries: Y = 0.2126 R + 0.7152 G + 0.0722 B.
template <int W>
CORAY_SIMD_INLINE vfloat<W> luminance(const vfloat<W>& r, const vfloat<W>& g, const vfloat<W>& b) {
  return madd(vfloat<W>(0.2126f), r, madd(vfloat<W>(0.7152f), g, vfloat<W>(0.0722f) * b));
}

// v in [0, 1] -> encoded value in [0, 1].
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

// One group of W pixels, channels in place: sanitise, operator, clamp, encode.
template <int W, TonemapOperator kOp, TonemapEncoding kEnc>
CORAY_SIMD_INLINE void map_pixels(vfloat<W>& r, vfloat<W>& g, vfloat<W>& b, vfloat<W>& a,
                                  const TonemapMapParams& p) {
  using F = vfloat<W>;
  sanitize(r, g, b);
  if constexpr (kOp == TonemapOperator::kReinhard) {
    // rgb * L_d / L = rgb * scale * (1 + L_s / L_w^2) / (1 + L_s): no division by L,
    // every factor finite (scale <= 1e12, inv_white2 <= 1e6, L_s <= kMaxInput).
    const F ls = min(F(p.scale) * luminance(r, g, b), F(kMaxInput));
    const F f = madd(ls, F(p.inv_white2), F::one()) / (ls + F::one());
    const F s = F(p.scale) * f;
    r = r * s;
    g = g * s;
    b = b * s;
  } else if constexpr (kOp == TonemapOperator::kExposure) {
    r = r * F(p.scale);
    g = g * F(p.scale);
    b = b * F(p.scale);
  }
  r = min(r, F::one());  // products of finite non-negatives: >= 0, maybe +inf, no NaN
  g = min(g, F::one());
  b = min(b, F::one());
  a = min(max(a, F::zero()), F::one());
  r = encode<W, kEnc>(r, p.inv_gamma);
  g = encode<W, kEnc>(g, p.inv_gamma);
  b = encode<W, kEnc>(b, p.inv_gamma);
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

template <int W, TonemapOperator kOp, TonemapEncoding kEnc>
void map_rgba8_rows(const RgbaImageView& image, int y0, int y1, const TonemapMapParams& p, uint8_t* dst,
                    std::size_t dst_stride) {
  using F = vfloat<W>;
  ChunkSoa c;
  alignas(64) int32_t packed[kChunk];
  for (int y = y0; y < y1; ++y) {
    const float* row = image.pixels + std::size_t(y) * image.row_stride;
    uint8_t* out = dst + std::size_t(y) * dst_stride;
    for (int x0 = 0; x0 < image.width; x0 += kChunk) {
      const int n = std::min(kChunk, image.width - x0);
      split<W>(row + 4 * std::size_t(x0), n, c);
      for (int i = 0; i < n; i += W) {
        F r = F::load(c.r + i), g = F::load(c.g + i), b = F::load(c.b + i), a = F::load(c.a + i);
        map_pixels<W, kOp, kEnc>(r, g, b, a, p);
        F offset = F::zero();
        if (p.dither) offset = dither_offset<W>(vint<W>(x0 + i) + vint<W>::step(), y);
        const vint<W> q = quantize(r, offset) | (quantize(g, offset) << 8) | (quantize(b, offset) << 16) |
                          (quantize(a, F::zero()) << 24);
        store(packed + i, q);
      }
      std::memcpy(out + 4 * std::size_t(x0), packed, 4 * std::size_t(n));  // little-endian R, G, B, A
    }
  }
}

template <int W, TonemapOperator kOp, TonemapEncoding kEnc>
void map_float_rows(const RgbaImageView& image, int y0, int y1, const TonemapMapParams& p, float* dst,
                    std::size_t dst_stride) {
  using F = vfloat<W>;
  ChunkSoa c;
  for (int y = y0; y < y1; ++y) {
    const float* row = image.pixels + std::size_t(y) * image.row_stride;
    float* out = dst + std::size_t(y) * dst_stride;
    for (int x0 = 0; x0 < image.width; x0 += kChunk) {
      const int n = std::min(kChunk, image.width - x0);
      split<W>(row + 4 * std::size_t(x0), n, c);
      for (int i = 0; i < n; i += W) {
        F r = F::load(c.r + i), g = F::load(c.g + i), b = F::load(c.b + i), a = F::load(c.a + i);
        map_pixels<W, kOp, kEnc>(r, g, b, a, p);
        store(c.r + i, r);
        store(c.g + i, g);
        store(c.b + i, b);
        store(c.a + i, a);
      }
      float* o = out + 4 * std::size_t(x0);
      for (int i = 0; i < n; ++i) {
        o[4 * i + 0] = c.r[i];
        o[4 * i + 1] = c.g[i];
        o[4 * i + 2] = c.b[i];
        o[4 * i + 3] = c.a[i];
      }
    }
  }
}

// Runtime (operator, encoding) -> the specialised row loop.
template <int W, TonemapOperator kOp>
void map_rgba8_op(const RgbaImageView& im, int y0, int y1, const TonemapMapParams& p, uint8_t* dst, std::size_t s) {
  switch (p.encoding) {
    case TonemapEncoding::kSrgb: return map_rgba8_rows<W, kOp, TonemapEncoding::kSrgb>(im, y0, y1, p, dst, s);
    case TonemapEncoding::kGamma: return map_rgba8_rows<W, kOp, TonemapEncoding::kGamma>(im, y0, y1, p, dst, s);
    case TonemapEncoding::kLinear: return map_rgba8_rows<W, kOp, TonemapEncoding::kLinear>(im, y0, y1, p, dst, s);
  }
}
template <int W>
void map_rgba8(const RgbaImageView& im, int y0, int y1, const TonemapMapParams& p, uint8_t* dst, std::size_t s) {
  switch (p.op) {
    case TonemapOperator::kReinhard: return map_rgba8_op<W, TonemapOperator::kReinhard>(im, y0, y1, p, dst, s);
    case TonemapOperator::kExposure: return map_rgba8_op<W, TonemapOperator::kExposure>(im, y0, y1, p, dst, s);
    case TonemapOperator::kClamp: return map_rgba8_op<W, TonemapOperator::kClamp>(im, y0, y1, p, dst, s);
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

template <int W>
void reduce_blocks(const RgbaImageView& image, int by0, int by1, float* out) {
  using F = vfloat<W>;
  constexpr int B = kLogAverageBlock;
  const int bx_count = (image.width + B - 1) / B;
  // Column sums over the block's rows, padded to whole chunks.
  std::vector<float> colsum(std::size_t((image.width + kChunk - 1) / kChunk * kChunk) + B, 0.0f);
  ChunkSoa c;
  for (int by = by0; by < by1; ++by) {
    const int y0 = by * B, y1 = std::min(y0 + B, image.height);
    std::fill(colsum.begin(), colsum.end(), 0.0f);
    for (int y = y0; y < y1; ++y) {
      const float* row = image.pixels + std::size_t(y) * image.row_stride;
      for (int x0 = 0; x0 < image.width; x0 += kChunk) {
        const int n = std::min(kChunk, image.width - x0);
        split<W>(row + 4 * std::size_t(x0), n, c);
        for (int i = 0; i < n; i += W) {
          F r = F::load(c.r + i), g = F::load(c.g + i), b = F::load(c.b + i);
          sanitize(r, g, b);
          float* s = colsum.data() + x0 + i;
          storeu(s, F::loadu(s) + luminance(r, g, b));
        }
      }
    }
    float* o = out + std::size_t(by - by0) * bx_count;
    const float rows = float(y1 - y0);
    for (int bx = 0; bx < bx_count; ++bx) {
      const int x0 = bx * B, x1 = std::min(x0 + B, image.width);
      float sum = 0.0f;
      for (int x = x0; x < x1; ++x) sum += colsum[x];
      o[bx] = sum / (rows * float(x1 - x0));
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
  TonemapKernels k;
  k.isa_name = name;
  k.width = W;
  k.reduce_blocks = &tonemap_detail::reduce_blocks<W>;
  k.log_sum = &tonemap_detail::log_sum<W>;
  k.map_rgba8 = &tonemap_detail::map_rgba8<W>;
  k.map_float = &tonemap_detail::map_float<W>;
  return k;
}

CORAY_ISA_END
