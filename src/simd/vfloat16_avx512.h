// vfloat<16> for AVX-512F. Lane semantics are those of vfloat<1> (see vfloat1.h),
// which is the test reference; rcp_fast is the 2^-14 estimate (vrcp14ps).
#pragma once

#include "vfloat8_avx2.h"
#include "vint16_avx512.h"

CORAY_ISA_BEGIN

template <> struct vfloat<16> {
  __m512 v;

  // -------------------------------------------------------------------------
  // Constructors / casts
  vfloat() = default;
  CORAY_SIMD_INLINE vfloat(__m512 a) : v(a) {}
  CORAY_SIMD_INLINE vfloat(float f) : v(_mm512_set1_ps(f)) {}
  // Concatenation of two 8-lane vectors (lanes 0..7, then 8..15).
  CORAY_SIMD_INLINE vfloat(const vfloat8& lo, const vfloat8& hi)
      : v(_mm512_castpd_ps(_mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_castps_pd(lo.v)), _mm256_castps_pd(hi.v), 1))) {}

  // -------------------------------------------------------------------------
  // Constants
  static CORAY_SIMD_INLINE vfloat zero() { return _mm512_setzero_ps(); }
  static CORAY_SIMD_INLINE vfloat one() { return _mm512_set1_ps(1.0f); }
  static CORAY_SIMD_INLINE vfloat pos_inf() { return _mm512_set1_ps(std::numeric_limits<float>::infinity()); }
  static CORAY_SIMD_INLINE vfloat neg_inf() { return _mm512_set1_ps(-std::numeric_limits<float>::infinity()); }
  static CORAY_SIMD_INLINE vfloat nan() { return _mm512_set1_ps(std::numeric_limits<float>::quiet_NaN()); }
  static CORAY_SIMD_INLINE vfloat step() {
    return _mm512_setr_ps(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f, 8.0f, 9.0f, 10.0f, 11.0f, 12.0f, 13.0f, 14.0f, 15.0f);
  }

  // -------------------------------------------------------------------------
  // Loads (load: 64-byte aligned; masked: no alignment needed, inactive lanes are 0
  // and not read)
  static CORAY_SIMD_INLINE vfloat load(const float* p) { return _mm512_load_ps(p); }
  static CORAY_SIMD_INLINE vfloat loadu(const float* p) { return _mm512_loadu_ps(p); }
  static CORAY_SIMD_INLINE vfloat load(const vmask16& m, const float* p) { return _mm512_maskz_loadu_ps(m.v, p); }
  static CORAY_SIMD_INLINE vfloat loadu(const vmask16& m, const float* p) { return _mm512_maskz_loadu_ps(m.v, p); }
  static CORAY_SIMD_INLINE vfloat broadcast(const float* p) { return _mm512_set1_ps(*p); }

  // -------------------------------------------------------------------------
  // Element access
  CORAY_SIMD_INLINE float operator[](int i) const { return v[i]; }
};

CORAY_SIMD_INLINE void insert(vfloat16& a, int i, float x) {
  a.v = _mm512_mask_mov_ps(a.v, static_cast<__mmask16>(1u << i), _mm512_set1_ps(x));
}

// ---------------------------------------------------------------------------
// Stores (store: 64-byte aligned; masked: no alignment needed, inactive lanes are not
// written)
CORAY_SIMD_INLINE void store(float* p, const vfloat16& a) { _mm512_store_ps(p, a.v); }
CORAY_SIMD_INLINE void storeu(float* p, const vfloat16& a) { _mm512_storeu_ps(p, a.v); }
CORAY_SIMD_INLINE void store(const vmask16& m, float* p, const vfloat16& a) { _mm512_mask_storeu_ps(p, m.v, a.v); }
CORAY_SIMD_INLINE void storeu(const vmask16& m, float* p, const vfloat16& a) { _mm512_mask_storeu_ps(p, m.v, a.v); }

// ---------------------------------------------------------------------------
// Casts and conversions
CORAY_SIMD_INLINE vfloat16 asFloat(const vint16& a) { return _mm512_castsi512_ps(a.v); }
CORAY_SIMD_INLINE vint16 asInt(const vfloat16& a) { return _mm512_castps_si512(a.v); }
CORAY_SIMD_INLINE vfloat16 toFloat(const vint16& a) { return _mm512_cvtepi32_ps(a.v); }
// Truncating; NaN and values outside the int32 range give INT32_MIN.
CORAY_SIMD_INLINE vint16 toInt(const vfloat16& a) { return _mm512_cvttps_epi32(a.v); }

// ---------------------------------------------------------------------------
// Arithmetic operators
namespace simd_detail {
CORAY_SIMD_INLINE __m512 bits_and16(__m512 a, uint32_t m) { return _mm512_castsi512_ps(_mm512_and_epi32(_mm512_castps_si512(a), _mm512_set1_epi32(static_cast<int32_t>(m)))); }
CORAY_SIMD_INLINE __m512 bits_xor16(__m512 a, __m512 b) { return _mm512_castsi512_ps(_mm512_xor_epi32(_mm512_castps_si512(a), _mm512_castps_si512(b))); }
CORAY_SIMD_INLINE __m512 bits_or16(__m512 a, __m512 b) { return _mm512_castsi512_ps(_mm512_or_epi32(_mm512_castps_si512(a), _mm512_castps_si512(b))); }
CORAY_SIMD_INLINE __m512 inf16() { return _mm512_set1_ps(std::numeric_limits<float>::infinity()); }
}  // namespace simd_detail
CORAY_SIMD_INLINE vfloat16 operator+(const vfloat16& a) { return a; }
CORAY_SIMD_INLINE vfloat16 operator-(const vfloat16& a) { return simd_detail::bits_xor16(a.v, _mm512_set1_ps(-0.0f)); }
CORAY_SIMD_INLINE vfloat16 operator+(const vfloat16& a, const vfloat16& b) { return _mm512_add_ps(a.v, b.v); }
CORAY_SIMD_INLINE vfloat16 operator-(const vfloat16& a, const vfloat16& b) { return _mm512_sub_ps(a.v, b.v); }
CORAY_SIMD_INLINE vfloat16 operator*(const vfloat16& a, const vfloat16& b) { return _mm512_mul_ps(a.v, b.v); }
CORAY_SIMD_INLINE vfloat16 operator/(const vfloat16& a, const vfloat16& b) { return _mm512_div_ps(a.v, b.v); }
CORAY_SIMD_INLINE vfloat16& operator+=(vfloat16& a, const vfloat16& b) { return a = a + b; }
CORAY_SIMD_INLINE vfloat16& operator-=(vfloat16& a, const vfloat16& b) { return a = a - b; }
CORAY_SIMD_INLINE vfloat16& operator*=(vfloat16& a, const vfloat16& b) { return a = a * b; }
CORAY_SIMD_INLINE vfloat16& operator/=(vfloat16& a, const vfloat16& b) { return a = a / b; }

CORAY_SIMD_INLINE vfloat16 min(const vfloat16& a, const vfloat16& b) { return _mm512_min_ps(a.v, b.v); }
CORAY_SIMD_INLINE vfloat16 max(const vfloat16& a, const vfloat16& b) { return _mm512_max_ps(a.v, b.v); }
CORAY_SIMD_INLINE vfloat16 abs(const vfloat16& a) { return simd_detail::bits_and16(a.v, 0x7fffffffu); }
CORAY_SIMD_INLINE vfloat16 sqrt(const vfloat16& a) { return _mm512_sqrt_ps(a.v); }
// Hardware estimate (relative error <= 2^-14).
CORAY_SIMD_INLINE vfloat16 rcp_fast(const vfloat16& a) { return _mm512_rcp14_ps(a.v); }
// Estimate plus one Newton step (about 1 ulp). Where the estimate is +-0 or +-inf the
// estimate is returned as it is.
CORAY_SIMD_INLINE vfloat16 rcp(const vfloat16& a) {
  const __m512 r = _mm512_rcp14_ps(a.v);
  const __m512 e = _mm512_fnmadd_ps(a.v, r, _mm512_set1_ps(1.0f));
  const __m512 n = _mm512_fmadd_ps(r, e, r);
  const __mmask16 keep = _mm512_cmp_ps_mask(r, _mm512_setzero_ps(), _CMP_EQ_OQ) |
                         _mm512_cmp_ps_mask(abs(vfloat16(r)).v, simd_detail::inf16(), _CMP_EQ_OQ);
  return _mm512_mask_blend_ps(keep, n, r);
}
// Estimate plus one Newton step; rsqrt(+0) = +inf, rsqrt(-0) = -inf, rsqrt(+inf) = 0,
// negative inputs give NaN.
CORAY_SIMD_INLINE vfloat16 rsqrt(const vfloat16& a) {
  const __m512 r = _mm512_rsqrt14_ps(a.v);
  const __m512 h = _mm512_mul_ps(_mm512_mul_ps(a.v, _mm512_set1_ps(-0.5f)), r);
  const __m512 n = _mm512_fmadd_ps(h, _mm512_mul_ps(r, r), _mm512_mul_ps(r, _mm512_set1_ps(1.5f)));
  const __mmask16 keep = _mm512_cmp_ps_mask(r, _mm512_setzero_ps(), _CMP_EQ_OQ) |
                         _mm512_cmp_ps_mask(abs(vfloat16(r)).v, simd_detail::inf16(), _CMP_EQ_OQ);
  return _mm512_mask_blend_ps(keep, n, r);
}
CORAY_SIMD_INLINE vfloat16 floor(const vfloat16& a) { return _mm512_roundscale_ps(a.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC); }
CORAY_SIMD_INLINE vfloat16 ceil(const vfloat16& a) { return _mm512_roundscale_ps(a.v, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC); }
CORAY_SIMD_INLINE vfloat16 trunc(const vfloat16& a) { return _mm512_roundscale_ps(a.v, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC); }
// Nearest, ties to even.
CORAY_SIMD_INLINE vfloat16 round(const vfloat16& a) { return _mm512_roundscale_ps(a.v, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC); }
// madd = a*b+c, msub = a*b-c, nmadd = -a*b+c, nmsub = -a*b-c (fused)
CORAY_SIMD_INLINE vfloat16 madd(const vfloat16& a, const vfloat16& b, const vfloat16& c) { return _mm512_fmadd_ps(a.v, b.v, c.v); }
CORAY_SIMD_INLINE vfloat16 msub(const vfloat16& a, const vfloat16& b, const vfloat16& c) { return _mm512_fmsub_ps(a.v, b.v, c.v); }
CORAY_SIMD_INLINE vfloat16 nmadd(const vfloat16& a, const vfloat16& b, const vfloat16& c) { return _mm512_fnmadd_ps(a.v, b.v, c.v); }
CORAY_SIMD_INLINE vfloat16 nmsub(const vfloat16& a, const vfloat16& b, const vfloat16& c) { return _mm512_fnmsub_ps(a.v, b.v, c.v); }

// ---------------------------------------------------------------------------
// Sign helpers
// True where the sign bit is set (so -0.0 and negative NaNs count as negative).
CORAY_SIMD_INLINE vmask16 signbit_mask(const vfloat16& a) {
  return vmask16::from_kmask(_mm512_cmp_epi32_mask(_mm512_castps_si512(a.v), _mm512_setzero_si512(), _MM_CMPINT_LT));
}
// a with its sign flipped where b's sign bit is set.
CORAY_SIMD_INLINE vfloat16 xorsign(const vfloat16& a, const vfloat16& b) {
  return simd_detail::bits_xor16(a.v, simd_detail::bits_and16(b.v, 0x80000000u));
}
// |a| with the sign bit of b.
CORAY_SIMD_INLINE vfloat16 copysign(const vfloat16& a, const vfloat16& b) {
  return simd_detail::bits_or16(simd_detail::bits_and16(a.v, 0x7fffffffu), simd_detail::bits_and16(b.v, 0x80000000u));
}

// ---------------------------------------------------------------------------
// Comparisons (ordered: false when either is NaN, except != which is then true), select
#define CORAY_F16_CMP(op, pred) \
  CORAY_SIMD_INLINE vmask16 op(const vfloat16& a, const vfloat16& b) { return vmask16::from_kmask(_mm512_cmp_ps_mask(a.v, b.v, pred)); }
CORAY_F16_CMP(operator==, _CMP_EQ_OQ)
CORAY_F16_CMP(operator!=, _CMP_NEQ_UQ)
CORAY_F16_CMP(operator<, _CMP_LT_OQ)
CORAY_F16_CMP(operator<=, _CMP_LE_OQ)
CORAY_F16_CMP(operator>, _CMP_GT_OQ)
CORAY_F16_CMP(operator>=, _CMP_GE_OQ)
#undef CORAY_F16_CMP
CORAY_SIMD_INLINE vmask16 isnan(const vfloat16& a) { return vmask16::from_kmask(_mm512_cmp_ps_mask(a.v, a.v, _CMP_UNORD_Q)); }
CORAY_SIMD_INLINE vmask16 isfinite(const vfloat16& a) {
  return vmask16::from_kmask(_mm512_cmp_ps_mask(abs(a).v, simd_detail::inf16(), _CMP_LT_OQ));
}
CORAY_SIMD_INLINE vfloat16 select(const vmask16& m, const vfloat16& a, const vfloat16& b) { return _mm512_mask_blend_ps(m.v, b.v, a.v); }

// ---------------------------------------------------------------------------
// Reductions; the masked forms reduce over the valid lanes only and return the
// identity (+inf for min, -inf for max, 0 for add) when none is valid. The two 8-lane
// halves are combined lane-wise first.
CORAY_SIMD_INLINE vfloat8 lower_half(const vfloat16& a) { return _mm512_castps512_ps256(a.v); }
CORAY_SIMD_INLINE vfloat8 upper_half(const vfloat16& a) { return _mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(a.v), 1)); }
CORAY_SIMD_INLINE float reduce_min(const vfloat16& a) { return reduce_min(min(lower_half(a), upper_half(a))); }
CORAY_SIMD_INLINE float reduce_max(const vfloat16& a) { return reduce_max(max(lower_half(a), upper_half(a))); }
CORAY_SIMD_INLINE float reduce_add(const vfloat16& a) { return reduce_add(lower_half(a) + upper_half(a)); }
CORAY_SIMD_INLINE float reduce_min(const vmask16& m, const vfloat16& a) { return reduce_min(select(m, a, vfloat16::pos_inf())); }
CORAY_SIMD_INLINE float reduce_max(const vmask16& m, const vfloat16& a) { return reduce_max(select(m, a, vfloat16::neg_inf())); }
CORAY_SIMD_INLINE float reduce_add(const vmask16& m, const vfloat16& a) { return reduce_add(select(m, a, vfloat16::zero())); }

// ---------------------------------------------------------------------------
// Gather: base[index]; the masked form gives 0 in inactive lanes and reads nothing there.
CORAY_SIMD_INLINE vfloat16 gather(const float* base, const vint16& index) { return _mm512_i32gather_ps(index.v, base, 4); }
CORAY_SIMD_INLINE vfloat16 gather(const vmask16& m, const float* base, const vint16& index) {
  return _mm512_mask_i32gather_ps(_mm512_setzero_ps(), m.v, index.v, base, 4);
}

CORAY_ISA_END
