// Interleaved RGBA pixels <-> one packet per channel ("AoS <-> SoA") in registers, for
// every width of the translation unit (W = 1 included), and the lane <-> pixel maps
// that go with it.
//
// transpose4_lanes(a, b, c, d) transposes the 4x4 matrix of 32-bit values that each
// 128-bit lane of the four packets forms (rows a, b, c, d): eight unpack shuffles for
// the four packets on every ISA, none across 128-bit lanes (a cross-lane permute
// measured 4 to 6 times an in-lane shuffle on Zen 1). Applied twice it gives back the
// input.
//
// load_rgba(p, r, g, b, a) reads W consecutive pixels (4 * W floats from p, no
// alignment needed) as four plain loads plus transpose4_lanes; store_rgba writes them
// back the same way, so store_rgba(load_rgba(p)) copies the pixels bit for bit. The
// price of staying inside 128-bit lanes is the lane order: lane j of each channel holds
// pixel
//
//     rgba_lane_pixel<W>(j) = (j % 4) * (W / 4) + j / 4        (W >= 4; 0 for W = 1)
//
// of the group, on every ISA and for the pair types too (their halves are consecutive
// 128-bit lanes): natural order for W = 4, (0 2 4 6 1 3 5 7) for W = 8, (0 4 8 12 1 5
// ...) for W = 16. Lane-wise maths does not care; code that stores per pixel maps lanes
// with rgba_lane_pixel (compile-time), rgba_lane_pixels<W>() (the same as a packet) or
// rgba_pixel_order(v), which moves lane j of v to lane rgba_lane_pixel<W>(j), giving
// one value per pixel in pixel order (e.g. packed rgba8 pixels ready for a plain store).
//
// Tested against a scalar reference for every width of every ISA the CPU runs
// (tests/simd/transpose_test_<isa>.cpp).
#pragma once

#include "simd.h"

CORAY_ISA_BEGIN

// ---------------------------------------------------------------------------
// Lane <-> pixel maps (every W)
template <int W>
constexpr int rgba_lane_pixel(int lane) {
  return W < 4 ? 0 : (lane % 4) * (W / 4) + lane / 4;
}

template <int W>
CORAY_SIMD_INLINE vint<W> rgba_lane_pixels() {
  if constexpr (W < 4) {
    return vint<W>::zero();
  } else {
    const vint<W> lane = vint<W>::step();
    return (lane & vint<W>(3)) * vint<W>(W / 4) + srl(lane, 2);
  }
}

// ---------------------------------------------------------------------------
// transpose4_lanes
#if defined(__SSE4_2__)
CORAY_SIMD_INLINE void transpose4_lanes(vfloat4& a, vfloat4& b, vfloat4& c, vfloat4& d) {
  const __m128 t0 = _mm_unpacklo_ps(a.v, b.v);  // a0 b0 a1 b1
  const __m128 t1 = _mm_unpackhi_ps(a.v, b.v);  // a2 b2 a3 b3
  const __m128 t2 = _mm_unpacklo_ps(c.v, d.v);  // c0 d0 c1 d1
  const __m128 t3 = _mm_unpackhi_ps(c.v, d.v);  // c2 d2 c3 d3
  a.v = _mm_movelh_ps(t0, t2);                  // a0 b0 c0 d0
  b.v = _mm_movehl_ps(t2, t0);                  // a1 b1 c1 d1
  c.v = _mm_movelh_ps(t1, t3);
  d.v = _mm_movehl_ps(t3, t1);
}
#endif

#if defined(__AVX2__)
// vfloat8 is native AVX2 in the AVX2 and AVX-512 translation units; the same shuffles
// per 128-bit lane (unpck*pd moves the 64-bit pairs that movelh/movehl move above).
CORAY_SIMD_INLINE void transpose4_lanes(vfloat8& a, vfloat8& b, vfloat8& c, vfloat8& d) {
  const __m256d t0 = _mm256_castps_pd(_mm256_unpacklo_ps(a.v, b.v));
  const __m256d t1 = _mm256_castps_pd(_mm256_unpackhi_ps(a.v, b.v));
  const __m256d t2 = _mm256_castps_pd(_mm256_unpacklo_ps(c.v, d.v));
  const __m256d t3 = _mm256_castps_pd(_mm256_unpackhi_ps(c.v, d.v));
  a.v = _mm256_castpd_ps(_mm256_unpacklo_pd(t0, t2));
  b.v = _mm256_castpd_ps(_mm256_unpackhi_pd(t0, t2));
  c.v = _mm256_castpd_ps(_mm256_unpacklo_pd(t1, t3));
  d.v = _mm256_castpd_ps(_mm256_unpackhi_pd(t1, t3));
}
#elif defined(__SSE4_2__)
// vfloat8 = two vfloat4 halves.
CORAY_SIMD_INLINE void transpose4_lanes(vfloat8& a, vfloat8& b, vfloat8& c, vfloat8& d) {
  transpose4_lanes(a.lo, b.lo, c.lo, d.lo);
  transpose4_lanes(a.hi, b.hi, c.hi, d.hi);
}
#endif

#if defined(__AVX512F__)
CORAY_SIMD_INLINE void transpose4_lanes(vfloat16& a, vfloat16& b, vfloat16& c, vfloat16& d) {
  const __m512d t0 = _mm512_castps_pd(_mm512_unpacklo_ps(a.v, b.v));
  const __m512d t1 = _mm512_castps_pd(_mm512_unpackhi_ps(a.v, b.v));
  const __m512d t2 = _mm512_castps_pd(_mm512_unpacklo_ps(c.v, d.v));
  const __m512d t3 = _mm512_castps_pd(_mm512_unpackhi_ps(c.v, d.v));
  a.v = _mm512_castpd_ps(_mm512_unpacklo_pd(t0, t2));
  b.v = _mm512_castpd_ps(_mm512_unpackhi_pd(t0, t2));
  c.v = _mm512_castpd_ps(_mm512_unpacklo_pd(t1, t3));
  d.v = _mm512_castpd_ps(_mm512_unpackhi_pd(t1, t3));
}
#elif defined(__AVX2__)
// vfloat16 = two vfloat8 halves.
CORAY_SIMD_INLINE void transpose4_lanes(vfloat16& a, vfloat16& b, vfloat16& c, vfloat16& d) {
  transpose4_lanes(a.lo, b.lo, c.lo, d.lo);
  transpose4_lanes(a.hi, b.hi, c.hi, d.hi);
}
#endif

// ---------------------------------------------------------------------------
// Interleaved RGBA loads and stores
template <int W>
CORAY_SIMD_INLINE void load_rgba(const float* p, vfloat<W>& r, vfloat<W>& g, vfloat<W>& b, vfloat<W>& a) {
  if constexpr (W == 1) {
    r = p[0], g = p[1], b = p[2], a = p[3];
  } else {
    r = vfloat<W>::loadu(p);
    g = vfloat<W>::loadu(p + W);
    b = vfloat<W>::loadu(p + 2 * W);
    a = vfloat<W>::loadu(p + 3 * W);
    transpose4_lanes(r, g, b, a);
  }
}

template <int W>
CORAY_SIMD_INLINE void store_rgba(float* p, vfloat<W> r, vfloat<W> g, vfloat<W> b, vfloat<W> a) {
  if constexpr (W == 1) {
    p[0] = r[0], p[1] = g[0], p[2] = b[0], p[3] = a[0];
  } else {
    transpose4_lanes(r, g, b, a);
    storeu(p, r);
    storeu(p + W, g);
    storeu(p + 2 * W, b);
    storeu(p + 3 * W, a);
  }
}

// ---------------------------------------------------------------------------
// rgba_pixel_order: lane j -> lane rgba_lane_pixel<W>(j)
CORAY_SIMD_INLINE vint1 rgba_pixel_order(const vint1& v) { return v; }

#if defined(__SSE4_2__)
CORAY_SIMD_INLINE vint4 rgba_pixel_order(const vint4& v) { return v; }
#endif

#if defined(__AVX2__)
CORAY_SIMD_INLINE vint8 rgba_pixel_order(const vint8& v) {
  // Pixel i sits in lane (i % 2) * 4 + i / 2.
  return _mm256_permutevar8x32_epi32(v.v, _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7));
}
#elif defined(__SSE4_2__)
CORAY_SIMD_INLINE vint8 rgba_pixel_order(const vint8& v) {
  // lo holds pixels 0 2 4 6, hi pixels 1 3 5 7.
  return vint8(vint4(_mm_unpacklo_epi32(v.lo.v, v.hi.v)), vint4(_mm_unpackhi_epi32(v.lo.v, v.hi.v)));
}
#endif

#if defined(__AVX512F__)
CORAY_SIMD_INLINE vint16 rgba_pixel_order(const vint16& v) {
  // Pixel i sits in lane (i % 4) * 4 + i / 4.
  return _mm512_permutexvar_epi32(_mm512_setr_epi32(0, 4, 8, 12, 1, 5, 9, 13, 2, 6, 10, 14, 3, 7, 11, 15), v.v);
}
#elif defined(__AVX2__)
CORAY_SIMD_INLINE vint16 rgba_pixel_order(const vint16& v) {
  // lo holds pixels (0 4 8 12 | 1 5 9 13), hi (2 6 10 14 | 3 7 11 15): interleaving
  // the halves gives (0 2 4 6 | 1 3 5 7) and (8 10 12 14 | 9 11 13 15), which the
  // 8-lane order then sorts.
  const vint8 lo(_mm256_unpacklo_epi32(v.lo.v, v.hi.v));
  const vint8 hi(_mm256_unpackhi_epi32(v.lo.v, v.hi.v));
  return vint16(rgba_pixel_order(lo), rgba_pixel_order(hi));
}
#endif

CORAY_ISA_END
