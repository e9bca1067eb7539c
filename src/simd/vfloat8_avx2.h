// vfloat<8> for AVX2 + FMA (also used by the AVX-512 translation units).
// Lane semantics are those of vfloat<1> (see vfloat1.h), which is the test reference.
#pragma once

#include "vfloat4_sse4.h"
#include "vint8_avx2.h"

CORAY_ISA_BEGIN

template <> struct vfloat<8> {
  __m256 v;

  // -------------------------------------------------------------------------
  // Constructors / casts
  vfloat() = default;
  CORAY_SIMD_INLINE vfloat(__m256 a) : v(a) {}
  CORAY_SIMD_INLINE vfloat(float f) : v(_mm256_set1_ps(f)) {}
  CORAY_SIMD_INLINE vfloat(float a, float b, float c, float d, float e, float f, float g, float h)
      : v(_mm256_setr_ps(a, b, c, d, e, f, g, h)) {}
  // Concatenation of two 4-lane vectors (lanes 0..3, then 4..7).
  CORAY_SIMD_INLINE vfloat(const vfloat4& lo, const vfloat4& hi) : v(_mm256_insertf128_ps(_mm256_castps128_ps256(lo.v), hi.v, 1)) {}

  // -------------------------------------------------------------------------
  // Constants
  static CORAY_SIMD_INLINE vfloat zero() { return _mm256_setzero_ps(); }
  static CORAY_SIMD_INLINE vfloat one() { return _mm256_set1_ps(1.0f); }
  static CORAY_SIMD_INLINE vfloat pos_inf() { return _mm256_set1_ps(std::numeric_limits<float>::infinity()); }
  static CORAY_SIMD_INLINE vfloat neg_inf() { return _mm256_set1_ps(-std::numeric_limits<float>::infinity()); }
  static CORAY_SIMD_INLINE vfloat nan() { return _mm256_set1_ps(std::numeric_limits<float>::quiet_NaN()); }
  static CORAY_SIMD_INLINE vfloat step() { return _mm256_setr_ps(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f); }

  // -------------------------------------------------------------------------
  // Loads (load: 32-byte aligned; masked: inactive lanes are 0 and not read)
  static CORAY_SIMD_INLINE vfloat load(const float* p) { return _mm256_load_ps(p); }
  static CORAY_SIMD_INLINE vfloat loadu(const float* p) { return _mm256_loadu_ps(p); }
  static CORAY_SIMD_INLINE vfloat loadu(const vmask8& m, const float* p) { return _mm256_maskload_ps(p, m.vi()); }
  static CORAY_SIMD_INLINE vfloat load(const vmask8& m, const float* p) { return _mm256_maskload_ps(p, m.vi()); }
  static CORAY_SIMD_INLINE vfloat broadcast(const float* p) { return _mm256_broadcast_ss(p); }

  // -------------------------------------------------------------------------
  // Element access
  CORAY_SIMD_INLINE float operator[](int i) const { return v[i]; }
};

CORAY_SIMD_INLINE void insert(vfloat8& a, int i, float x) { a.v[i] = x; }

// ---------------------------------------------------------------------------
// Stores (store: 32-byte aligned; masked: inactive lanes are not written)
CORAY_SIMD_INLINE void store(float* p, const vfloat8& a) { _mm256_store_ps(p, a.v); }
CORAY_SIMD_INLINE void storeu(float* p, const vfloat8& a) { _mm256_storeu_ps(p, a.v); }
CORAY_SIMD_INLINE void store(const vmask8& m, float* p, const vfloat8& a) { _mm256_maskstore_ps(p, m.vi(), a.v); }
CORAY_SIMD_INLINE void storeu(const vmask8& m, float* p, const vfloat8& a) { _mm256_maskstore_ps(p, m.vi(), a.v); }

// ---------------------------------------------------------------------------
// Casts and conversions
CORAY_SIMD_INLINE vfloat8 asFloat(const vint8& a) { return _mm256_castsi256_ps(a.v); }
CORAY_SIMD_INLINE vint8 asInt(const vfloat8& a) { return _mm256_castps_si256(a.v); }
CORAY_SIMD_INLINE vfloat8 toFloat(const vint8& a) { return _mm256_cvtepi32_ps(a.v); }
// Truncating; NaN and values outside the int32 range give INT32_MIN.
CORAY_SIMD_INLINE vint8 toInt(const vfloat8& a) { return _mm256_cvttps_epi32(a.v); }

// ---------------------------------------------------------------------------
// Arithmetic operators
namespace simd_detail {
CORAY_SIMD_INLINE __m256 sign_mask8() { return _mm256_castsi256_ps(_mm256_set1_epi32(static_cast<int32_t>(0x80000000u))); }
}  // namespace simd_detail
CORAY_SIMD_INLINE vfloat8 operator+(const vfloat8& a) { return a; }
CORAY_SIMD_INLINE vfloat8 operator-(const vfloat8& a) { return _mm256_xor_ps(a.v, simd_detail::sign_mask8()); }
CORAY_SIMD_INLINE vfloat8 operator+(const vfloat8& a, const vfloat8& b) { return _mm256_add_ps(a.v, b.v); }
CORAY_SIMD_INLINE vfloat8 operator-(const vfloat8& a, const vfloat8& b) { return _mm256_sub_ps(a.v, b.v); }
CORAY_SIMD_INLINE vfloat8 operator*(const vfloat8& a, const vfloat8& b) { return _mm256_mul_ps(a.v, b.v); }
CORAY_SIMD_INLINE vfloat8 operator/(const vfloat8& a, const vfloat8& b) { return _mm256_div_ps(a.v, b.v); }
CORAY_SIMD_INLINE vfloat8& operator+=(vfloat8& a, const vfloat8& b) { return a = a + b; }
CORAY_SIMD_INLINE vfloat8& operator-=(vfloat8& a, const vfloat8& b) { return a = a - b; }
CORAY_SIMD_INLINE vfloat8& operator*=(vfloat8& a, const vfloat8& b) { return a = a * b; }
CORAY_SIMD_INLINE vfloat8& operator/=(vfloat8& a, const vfloat8& b) { return a = a / b; }

CORAY_SIMD_INLINE vfloat8 min(const vfloat8& a, const vfloat8& b) { return _mm256_min_ps(a.v, b.v); }
CORAY_SIMD_INLINE vfloat8 max(const vfloat8& a, const vfloat8& b) { return _mm256_max_ps(a.v, b.v); }
CORAY_SIMD_INLINE vfloat8 abs(const vfloat8& a) { return _mm256_andnot_ps(simd_detail::sign_mask8(), a.v); }
CORAY_SIMD_INLINE vfloat8 sqrt(const vfloat8& a) { return _mm256_sqrt_ps(a.v); }
// Hardware estimate (relative error <= 1.5*2^-12).
CORAY_SIMD_INLINE vfloat8 rcp_fast(const vfloat8& a) { return _mm256_rcp_ps(a.v); }
// Estimate plus one Newton step (a few ulp). Where the estimate is +-0 or +-inf
// (a = +-inf, +-0, denormal, or |a| >= 2^126) the estimate is returned as it is.
CORAY_SIMD_INLINE vfloat8 rcp(const vfloat8& a) {
  const __m256 r = _mm256_rcp_ps(a.v);
#if defined(__FMA__)
  const __m256 e = _mm256_fnmadd_ps(a.v, r, _mm256_set1_ps(1.0f));
  const __m256 n = _mm256_fmadd_ps(r, e, r);
#else
  const __m256 n = _mm256_mul_ps(r, _mm256_sub_ps(_mm256_set1_ps(2.0f), _mm256_mul_ps(a.v, r)));
#endif
  const __m256 keep = _mm256_or_ps(_mm256_cmp_ps(r, _mm256_setzero_ps(), _CMP_EQ_OQ),
                                   _mm256_cmp_ps(abs(vfloat8(r)).v, _mm256_set1_ps(std::numeric_limits<float>::infinity()), _CMP_EQ_OQ));
  return _mm256_blendv_ps(n, r, keep);
}
// Estimate plus one Newton step; rsqrt(+0) = +inf, rsqrt(-0) = -inf, rsqrt(+inf) = 0,
// denormals follow the estimate (+-inf), negative inputs give NaN.
CORAY_SIMD_INLINE vfloat8 rsqrt(const vfloat8& a) {
  const __m256 r = _mm256_rsqrt_ps(a.v);
  const __m256 h = _mm256_mul_ps(_mm256_mul_ps(a.v, _mm256_set1_ps(-0.5f)), r);
#if defined(__FMA__)
  const __m256 n = _mm256_fmadd_ps(h, _mm256_mul_ps(r, r), _mm256_mul_ps(r, _mm256_set1_ps(1.5f)));
#else
  const __m256 n = _mm256_add_ps(_mm256_mul_ps(h, _mm256_mul_ps(r, r)), _mm256_mul_ps(r, _mm256_set1_ps(1.5f)));
#endif
  const __m256 keep = _mm256_or_ps(_mm256_cmp_ps(r, _mm256_setzero_ps(), _CMP_EQ_OQ),
                                   _mm256_cmp_ps(abs(vfloat8(r)).v, _mm256_set1_ps(std::numeric_limits<float>::infinity()), _CMP_EQ_OQ));
  return _mm256_blendv_ps(n, r, keep);
}
CORAY_SIMD_INLINE vfloat8 floor(const vfloat8& a) { return _mm256_round_ps(a.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC); }
CORAY_SIMD_INLINE vfloat8 ceil(const vfloat8& a) { return _mm256_round_ps(a.v, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC); }
CORAY_SIMD_INLINE vfloat8 trunc(const vfloat8& a) { return _mm256_round_ps(a.v, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC); }
// Nearest, ties to even.
CORAY_SIMD_INLINE vfloat8 round(const vfloat8& a) { return _mm256_round_ps(a.v, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC); }
// madd = a*b+c, msub = a*b-c, nmadd = -a*b+c, nmsub = -a*b-c (fused with FMA)
#if defined(__FMA__)
CORAY_SIMD_INLINE vfloat8 madd(const vfloat8& a, const vfloat8& b, const vfloat8& c) { return _mm256_fmadd_ps(a.v, b.v, c.v); }
CORAY_SIMD_INLINE vfloat8 msub(const vfloat8& a, const vfloat8& b, const vfloat8& c) { return _mm256_fmsub_ps(a.v, b.v, c.v); }
CORAY_SIMD_INLINE vfloat8 nmadd(const vfloat8& a, const vfloat8& b, const vfloat8& c) { return _mm256_fnmadd_ps(a.v, b.v, c.v); }
CORAY_SIMD_INLINE vfloat8 nmsub(const vfloat8& a, const vfloat8& b, const vfloat8& c) { return _mm256_fnmsub_ps(a.v, b.v, c.v); }
#else
CORAY_SIMD_INLINE vfloat8 madd(const vfloat8& a, const vfloat8& b, const vfloat8& c) { return a * b + c; }
CORAY_SIMD_INLINE vfloat8 msub(const vfloat8& a, const vfloat8& b, const vfloat8& c) { return a * b - c; }
CORAY_SIMD_INLINE vfloat8 nmadd(const vfloat8& a, const vfloat8& b, const vfloat8& c) { return c - a * b; }
CORAY_SIMD_INLINE vfloat8 nmsub(const vfloat8& a, const vfloat8& b, const vfloat8& c) { return -(a * b) - c; }
#endif

// ---------------------------------------------------------------------------
// Sign helpers
// True where the sign bit is set (so -0.0 and negative NaNs count as negative).
CORAY_SIMD_INLINE vmask8 signbit_mask(const vfloat8& a) { return _mm256_srai_epi32(_mm256_castps_si256(a.v), 31); }
// a with its sign flipped where b's sign bit is set.
CORAY_SIMD_INLINE vfloat8 xorsign(const vfloat8& a, const vfloat8& b) { return _mm256_xor_ps(a.v, _mm256_and_ps(b.v, simd_detail::sign_mask8())); }
// |a| with the sign bit of b.
CORAY_SIMD_INLINE vfloat8 copysign(const vfloat8& a, const vfloat8& b) {
  return _mm256_or_ps(_mm256_andnot_ps(simd_detail::sign_mask8(), a.v), _mm256_and_ps(b.v, simd_detail::sign_mask8()));
}

// ---------------------------------------------------------------------------
// Comparisons (ordered: false when either is NaN, except != which is then true), select
CORAY_SIMD_INLINE vmask8 operator==(const vfloat8& a, const vfloat8& b) { return _mm256_cmp_ps(a.v, b.v, _CMP_EQ_OQ); }
CORAY_SIMD_INLINE vmask8 operator!=(const vfloat8& a, const vfloat8& b) { return _mm256_cmp_ps(a.v, b.v, _CMP_NEQ_UQ); }
CORAY_SIMD_INLINE vmask8 operator<(const vfloat8& a, const vfloat8& b) { return _mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ); }
CORAY_SIMD_INLINE vmask8 operator<=(const vfloat8& a, const vfloat8& b) { return _mm256_cmp_ps(a.v, b.v, _CMP_LE_OQ); }
CORAY_SIMD_INLINE vmask8 operator>(const vfloat8& a, const vfloat8& b) { return _mm256_cmp_ps(a.v, b.v, _CMP_GT_OQ); }
CORAY_SIMD_INLINE vmask8 operator>=(const vfloat8& a, const vfloat8& b) { return _mm256_cmp_ps(a.v, b.v, _CMP_GE_OQ); }
CORAY_SIMD_INLINE vmask8 isnan(const vfloat8& a) { return _mm256_cmp_ps(a.v, a.v, _CMP_UNORD_Q); }
CORAY_SIMD_INLINE vmask8 isfinite(const vfloat8& a) {
  return _mm256_cmp_ps(abs(a).v, _mm256_set1_ps(std::numeric_limits<float>::infinity()), _CMP_LT_OQ);
}
CORAY_SIMD_INLINE vfloat8 select(const vmask8& m, const vfloat8& a, const vfloat8& b) { return _mm256_blendv_ps(b.v, a.v, m.v); }

// ---------------------------------------------------------------------------
// Reductions; the masked forms reduce over the valid lanes only and return the
// identity (+inf for min, -inf for max, 0 for add) when none is valid. reduce_add
// adds the halves lane-wise first, then sums 4 lanes as vfloat4 does.
CORAY_SIMD_INLINE vfloat4 lower_half(const vfloat8& a) { return _mm256_castps256_ps128(a.v); }
CORAY_SIMD_INLINE vfloat4 upper_half(const vfloat8& a) { return _mm256_extractf128_ps(a.v, 1); }
CORAY_SIMD_INLINE float reduce_min(const vfloat8& a) { return reduce_min(min(lower_half(a), upper_half(a))); }
CORAY_SIMD_INLINE float reduce_max(const vfloat8& a) { return reduce_max(max(lower_half(a), upper_half(a))); }
CORAY_SIMD_INLINE float reduce_add(const vfloat8& a) { return reduce_add(lower_half(a) + upper_half(a)); }
CORAY_SIMD_INLINE float reduce_min(const vmask8& m, const vfloat8& a) { return reduce_min(select(m, a, vfloat8::pos_inf())); }
CORAY_SIMD_INLINE float reduce_max(const vmask8& m, const vfloat8& a) { return reduce_max(select(m, a, vfloat8::neg_inf())); }
CORAY_SIMD_INLINE float reduce_add(const vmask8& m, const vfloat8& a) { return reduce_add(select(m, a, vfloat8::zero())); }

// ---------------------------------------------------------------------------
// Gather: base[index]; the masked form gives 0 in inactive lanes and reads nothing there.
CORAY_SIMD_INLINE vfloat8 gather(const float* base, const vint8& index) { return _mm256_i32gather_ps(base, index.v, 4); }
CORAY_SIMD_INLINE vfloat8 gather(const vmask8& m, const float* base, const vint8& index) {
  return _mm256_mask_i32gather_ps(_mm256_setzero_ps(), base, index.v, m.v, 4);
}

CORAY_ISA_END
