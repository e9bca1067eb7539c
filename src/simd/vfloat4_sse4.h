// vfloat<4> for SSE4.1/4.2 (also used by the AVX2 and AVX-512 translation units,
// which then get VEX encoding, FMA, maskload/maskstore and hardware gathers).
// Lane semantics are those of vfloat<1> (see vfloat1.h), which is the test reference.
#pragma once

#include "vint4_sse4.h"

CORAY_ISA_BEGIN

template <> struct vfloat<4> {
  __m128 v;

  // -------------------------------------------------------------------------
  // Constructors / casts
  vfloat() = default;
  CORAY_SIMD_INLINE vfloat(__m128 a) : v(a) {}
  CORAY_SIMD_INLINE vfloat(float f) : v(_mm_set1_ps(f)) {}
  CORAY_SIMD_INLINE vfloat(float a, float b, float c, float d) : v(_mm_setr_ps(a, b, c, d)) {}

  // -------------------------------------------------------------------------
  // Constants
  static CORAY_SIMD_INLINE vfloat zero() { return _mm_setzero_ps(); }
  static CORAY_SIMD_INLINE vfloat one() { return _mm_set1_ps(1.0f); }
  static CORAY_SIMD_INLINE vfloat pos_inf() { return _mm_set1_ps(std::numeric_limits<float>::infinity()); }
  static CORAY_SIMD_INLINE vfloat neg_inf() { return _mm_set1_ps(-std::numeric_limits<float>::infinity()); }
  static CORAY_SIMD_INLINE vfloat nan() { return _mm_set1_ps(std::numeric_limits<float>::quiet_NaN()); }
  static CORAY_SIMD_INLINE vfloat step() { return _mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f); }

  // -------------------------------------------------------------------------
  // Loads (load: 16-byte aligned; masked: inactive lanes are 0 and not read)
  static CORAY_SIMD_INLINE vfloat load(const float* p) { return _mm_load_ps(p); }
  static CORAY_SIMD_INLINE vfloat loadu(const float* p) { return _mm_loadu_ps(p); }
  static CORAY_SIMD_INLINE vfloat loadu(const vmask4& m, const float* p) {
#if defined(__AVX__)
    return _mm_maskload_ps(p, m.vi());
#else
    const uint32_t bits = movemask(m);
    return _mm_setr_ps((bits & 1) ? p[0] : 0.0f, (bits & 2) ? p[1] : 0.0f, (bits & 4) ? p[2] : 0.0f,
                       (bits & 8) ? p[3] : 0.0f);
#endif
  }
  static CORAY_SIMD_INLINE vfloat load(const vmask4& m, const float* p) { return loadu(m, p); }
  static CORAY_SIMD_INLINE vfloat broadcast(const float* p) { return _mm_set1_ps(*p); }

  // -------------------------------------------------------------------------
  // Element access
  CORAY_SIMD_INLINE float operator[](int i) const { return v[i]; }
};

CORAY_SIMD_INLINE void insert(vfloat4& a, int i, float x) { a.v[i] = x; }

// ---------------------------------------------------------------------------
// Stores (store: 16-byte aligned; masked: inactive lanes are not written)
CORAY_SIMD_INLINE void store(float* p, const vfloat4& a) { _mm_store_ps(p, a.v); }
CORAY_SIMD_INLINE void storeu(float* p, const vfloat4& a) { _mm_storeu_ps(p, a.v); }
CORAY_SIMD_INLINE void storeu(const vmask4& m, float* p, const vfloat4& a) {
#if defined(__AVX__)
  _mm_maskstore_ps(p, m.vi(), a.v);
#else
  for (uint32_t bits = movemask(m); bits; bits &= bits - 1) {
    const int i = __builtin_ctz(bits);
    p[i] = a[i];
  }
#endif
}
CORAY_SIMD_INLINE void store(const vmask4& m, float* p, const vfloat4& a) { storeu(m, p, a); }

// ---------------------------------------------------------------------------
// Casts and conversions
CORAY_SIMD_INLINE vfloat4 asFloat(const vint4& a) { return _mm_castsi128_ps(a.v); }
CORAY_SIMD_INLINE vint4 asInt(const vfloat4& a) { return _mm_castps_si128(a.v); }
CORAY_SIMD_INLINE vfloat4 toFloat(const vint4& a) { return _mm_cvtepi32_ps(a.v); }
// Truncating; NaN and values outside the int32 range give INT32_MIN.
CORAY_SIMD_INLINE vint4 toInt(const vfloat4& a) { return _mm_cvttps_epi32(a.v); }

// ---------------------------------------------------------------------------
// Arithmetic operators
namespace simd_detail {
CORAY_SIMD_INLINE __m128 sign_mask4() { return _mm_castsi128_ps(_mm_set1_epi32(static_cast<int32_t>(0x80000000u))); }
}  // namespace simd_detail
CORAY_SIMD_INLINE vfloat4 operator+(const vfloat4& a) { return a; }
CORAY_SIMD_INLINE vfloat4 operator-(const vfloat4& a) { return _mm_xor_ps(a.v, simd_detail::sign_mask4()); }
CORAY_SIMD_INLINE vfloat4 operator+(const vfloat4& a, const vfloat4& b) { return _mm_add_ps(a.v, b.v); }
CORAY_SIMD_INLINE vfloat4 operator-(const vfloat4& a, const vfloat4& b) { return _mm_sub_ps(a.v, b.v); }
CORAY_SIMD_INLINE vfloat4 operator*(const vfloat4& a, const vfloat4& b) { return _mm_mul_ps(a.v, b.v); }
CORAY_SIMD_INLINE vfloat4 operator/(const vfloat4& a, const vfloat4& b) { return _mm_div_ps(a.v, b.v); }
CORAY_SIMD_INLINE vfloat4& operator+=(vfloat4& a, const vfloat4& b) { return a = a + b; }
CORAY_SIMD_INLINE vfloat4& operator-=(vfloat4& a, const vfloat4& b) { return a = a - b; }
CORAY_SIMD_INLINE vfloat4& operator*=(vfloat4& a, const vfloat4& b) { return a = a * b; }
CORAY_SIMD_INLINE vfloat4& operator/=(vfloat4& a, const vfloat4& b) { return a = a / b; }

CORAY_SIMD_INLINE vfloat4 min(const vfloat4& a, const vfloat4& b) { return _mm_min_ps(a.v, b.v); }
CORAY_SIMD_INLINE vfloat4 max(const vfloat4& a, const vfloat4& b) { return _mm_max_ps(a.v, b.v); }
CORAY_SIMD_INLINE vfloat4 abs(const vfloat4& a) { return _mm_andnot_ps(simd_detail::sign_mask4(), a.v); }
CORAY_SIMD_INLINE vfloat4 sqrt(const vfloat4& a) { return _mm_sqrt_ps(a.v); }
// Hardware estimate (relative error <= 1.5*2^-12).
CORAY_SIMD_INLINE vfloat4 rcp_fast(const vfloat4& a) { return _mm_rcp_ps(a.v); }
// Estimate plus one Newton step (a few ulp). Where the estimate is +-0 or +-inf
// (a = +-inf, +-0, denormal, or |a| >= 2^126) the estimate is returned as it is.
CORAY_SIMD_INLINE vfloat4 rcp(const vfloat4& a) {
  const __m128 r = _mm_rcp_ps(a.v);
#if defined(__FMA__)
  const __m128 e = _mm_fnmadd_ps(a.v, r, _mm_set1_ps(1.0f));
  const __m128 n = _mm_fmadd_ps(r, e, r);
#else
  const __m128 n = _mm_mul_ps(r, _mm_sub_ps(_mm_set1_ps(2.0f), _mm_mul_ps(a.v, r)));
#endif
  const __m128 keep = _mm_or_ps(_mm_cmpeq_ps(r, _mm_setzero_ps()),
                                _mm_cmpeq_ps(abs(vfloat4(r)).v, _mm_set1_ps(std::numeric_limits<float>::infinity())));
  return _mm_blendv_ps(n, r, keep);
}
// Estimate plus one Newton step; rsqrt(+0) = +inf, rsqrt(-0) = -inf, rsqrt(+inf) = 0,
// denormals follow the estimate (+-inf), negative inputs give NaN.
CORAY_SIMD_INLINE vfloat4 rsqrt(const vfloat4& a) {
  const __m128 r = _mm_rsqrt_ps(a.v);
  const __m128 h = _mm_mul_ps(_mm_mul_ps(a.v, _mm_set1_ps(-0.5f)), r);
#if defined(__FMA__)
  const __m128 n = _mm_fmadd_ps(h, _mm_mul_ps(r, r), _mm_mul_ps(r, _mm_set1_ps(1.5f)));
#else
  const __m128 n = _mm_add_ps(_mm_mul_ps(h, _mm_mul_ps(r, r)), _mm_mul_ps(r, _mm_set1_ps(1.5f)));
#endif
  const __m128 keep = _mm_or_ps(_mm_cmpeq_ps(r, _mm_setzero_ps()),
                                _mm_cmpeq_ps(abs(vfloat4(r)).v, _mm_set1_ps(std::numeric_limits<float>::infinity())));
  return _mm_blendv_ps(n, r, keep);
}
CORAY_SIMD_INLINE vfloat4 floor(const vfloat4& a) { return _mm_round_ps(a.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC); }
CORAY_SIMD_INLINE vfloat4 ceil(const vfloat4& a) { return _mm_round_ps(a.v, _MM_FROUND_TO_POS_INF | _MM_FROUND_NO_EXC); }
CORAY_SIMD_INLINE vfloat4 trunc(const vfloat4& a) { return _mm_round_ps(a.v, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC); }
// Nearest, ties to even.
CORAY_SIMD_INLINE vfloat4 round(const vfloat4& a) { return _mm_round_ps(a.v, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC); }
// madd = a*b+c, msub = a*b-c, nmadd = -a*b+c, nmsub = -a*b-c (fused with FMA)
#if defined(__FMA__)
CORAY_SIMD_INLINE vfloat4 madd(const vfloat4& a, const vfloat4& b, const vfloat4& c) { return _mm_fmadd_ps(a.v, b.v, c.v); }
CORAY_SIMD_INLINE vfloat4 msub(const vfloat4& a, const vfloat4& b, const vfloat4& c) { return _mm_fmsub_ps(a.v, b.v, c.v); }
CORAY_SIMD_INLINE vfloat4 nmadd(const vfloat4& a, const vfloat4& b, const vfloat4& c) { return _mm_fnmadd_ps(a.v, b.v, c.v); }
CORAY_SIMD_INLINE vfloat4 nmsub(const vfloat4& a, const vfloat4& b, const vfloat4& c) { return _mm_fnmsub_ps(a.v, b.v, c.v); }
#else
CORAY_SIMD_INLINE vfloat4 madd(const vfloat4& a, const vfloat4& b, const vfloat4& c) { return a * b + c; }
CORAY_SIMD_INLINE vfloat4 msub(const vfloat4& a, const vfloat4& b, const vfloat4& c) { return a * b - c; }
CORAY_SIMD_INLINE vfloat4 nmadd(const vfloat4& a, const vfloat4& b, const vfloat4& c) { return c - a * b; }
CORAY_SIMD_INLINE vfloat4 nmsub(const vfloat4& a, const vfloat4& b, const vfloat4& c) { return -(a * b) - c; }
#endif

// ---------------------------------------------------------------------------
// Sign helpers
// True where the sign bit is set (so -0.0 and negative NaNs count as negative).
CORAY_SIMD_INLINE vmask4 signbit_mask(const vfloat4& a) { return _mm_srai_epi32(_mm_castps_si128(a.v), 31); }
// a with its sign flipped where b's sign bit is set.
CORAY_SIMD_INLINE vfloat4 xorsign(const vfloat4& a, const vfloat4& b) { return _mm_xor_ps(a.v, _mm_and_ps(b.v, simd_detail::sign_mask4())); }
// |a| with the sign bit of b.
CORAY_SIMD_INLINE vfloat4 copysign(const vfloat4& a, const vfloat4& b) {
  return _mm_or_ps(_mm_andnot_ps(simd_detail::sign_mask4(), a.v), _mm_and_ps(b.v, simd_detail::sign_mask4()));
}

// ---------------------------------------------------------------------------
// Comparisons (ordered: false when either is NaN, except != which is then true), select
CORAY_SIMD_INLINE vmask4 operator==(const vfloat4& a, const vfloat4& b) { return _mm_cmpeq_ps(a.v, b.v); }
CORAY_SIMD_INLINE vmask4 operator!=(const vfloat4& a, const vfloat4& b) { return _mm_cmpneq_ps(a.v, b.v); }
CORAY_SIMD_INLINE vmask4 operator<(const vfloat4& a, const vfloat4& b) { return _mm_cmplt_ps(a.v, b.v); }
CORAY_SIMD_INLINE vmask4 operator<=(const vfloat4& a, const vfloat4& b) { return _mm_cmple_ps(a.v, b.v); }
CORAY_SIMD_INLINE vmask4 operator>(const vfloat4& a, const vfloat4& b) { return _mm_cmplt_ps(b.v, a.v); }
CORAY_SIMD_INLINE vmask4 operator>=(const vfloat4& a, const vfloat4& b) { return _mm_cmple_ps(b.v, a.v); }
CORAY_SIMD_INLINE vmask4 isnan(const vfloat4& a) { return _mm_cmpunord_ps(a.v, a.v); }
CORAY_SIMD_INLINE vmask4 isfinite(const vfloat4& a) {
  return _mm_cmplt_ps(abs(a).v, _mm_set1_ps(std::numeric_limits<float>::infinity()));
}
CORAY_SIMD_INLINE vfloat4 select(const vmask4& m, const vfloat4& a, const vfloat4& b) { return _mm_blendv_ps(b.v, a.v, m.v); }

// ---------------------------------------------------------------------------
// Reductions; the masked forms reduce over the valid lanes only and return the
// identity (+inf for min, -inf for max, 0 for add) when none is valid. reduce_add
// sums (a0+a1)+(a2+a3). With NaN lanes the result of min/max is unspecified.
namespace simd_detail {
CORAY_SIMD_INLINE __m128 swap_pairs_ps(__m128 a) { return _mm_shuffle_ps(a, a, _MM_SHUFFLE(2, 3, 0, 1)); }
CORAY_SIMD_INLINE __m128 swap_halves_ps(__m128 a) { return _mm_shuffle_ps(a, a, _MM_SHUFFLE(1, 0, 3, 2)); }
}  // namespace simd_detail
CORAY_SIMD_INLINE float reduce_min(const vfloat4& a) {
  const __m128 t = _mm_min_ps(a.v, simd_detail::swap_pairs_ps(a.v));
  return _mm_cvtss_f32(_mm_min_ps(t, simd_detail::swap_halves_ps(t)));
}
CORAY_SIMD_INLINE float reduce_max(const vfloat4& a) {
  const __m128 t = _mm_max_ps(a.v, simd_detail::swap_pairs_ps(a.v));
  return _mm_cvtss_f32(_mm_max_ps(t, simd_detail::swap_halves_ps(t)));
}
CORAY_SIMD_INLINE float reduce_add(const vfloat4& a) {
  const __m128 t = _mm_add_ps(a.v, simd_detail::swap_pairs_ps(a.v));
  return _mm_cvtss_f32(_mm_add_ps(t, simd_detail::swap_halves_ps(t)));
}
CORAY_SIMD_INLINE float reduce_min(const vmask4& m, const vfloat4& a) { return reduce_min(select(m, a, vfloat4::pos_inf())); }
CORAY_SIMD_INLINE float reduce_max(const vmask4& m, const vfloat4& a) { return reduce_max(select(m, a, vfloat4::neg_inf())); }
CORAY_SIMD_INLINE float reduce_add(const vmask4& m, const vfloat4& a) { return reduce_add(select(m, a, vfloat4::zero())); }

// ---------------------------------------------------------------------------
// Gather: base[index]; the masked form gives 0 in inactive lanes and reads nothing there.
CORAY_SIMD_INLINE vfloat4 gather(const float* base, const vint4& index) {
#if defined(__AVX2__)
  return _mm_i32gather_ps(base, index.v, 4);
#else
  return _mm_setr_ps(base[index[0]], base[index[1]], base[index[2]], base[index[3]]);
#endif
}
CORAY_SIMD_INLINE vfloat4 gather(const vmask4& m, const float* base, const vint4& index) {
#if defined(__AVX2__)
  return _mm_mask_i32gather_ps(_mm_setzero_ps(), base, index.v, m.v, 4);
#else
  const uint32_t bits = movemask(m);
  return _mm_setr_ps((bits & 1) ? base[index[0]] : 0.0f, (bits & 2) ? base[index[1]] : 0.0f,
                     (bits & 4) ? base[index[2]] : 0.0f, (bits & 8) ? base[index[3]] : 0.0f);
#endif
}

CORAY_ISA_END
