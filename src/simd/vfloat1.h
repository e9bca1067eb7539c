// vfloat<1>: scalar float, the reference for the wider vfloat<W> and the "no SIMD"
// baseline. Every operation gives the same bits as one lane of the SIMD forms, except:
//   * rcp, rcp_fast and rsqrt are exact here (1/x, 1/sqrt(x)); the SIMD forms are a
//     hardware estimate (rcp_fast: relative error <= 1.5*2^-12 on SSE/AVX, 2^-14 on
//     AVX-512) or the estimate plus one Newton step (rcp, rsqrt: a few ulp);
//   * reduce_add sums in a fixed tree order on SIMD (may differ in the last bits from
//     a left-to-right sum).
// min(a, b) / max(a, b) follow minps/maxps: the second operand is returned when either
// is NaN, and min(-0, +0) = +0 (b). madd/msub/nmadd are fused (one rounding) when the
// translation unit has FMA (__FMA__), else a rounded multiply then a rounded add.
#pragma once

#include "vint1.h"

#include <cmath>

CORAY_ISA_BEGIN

template <> struct vfloat<1> {
  float v;

  // -------------------------------------------------------------------------
  // Constructors / casts
  vfloat() = default;
  CORAY_SIMD_INLINE constexpr vfloat(float f) : v(f) {}

  // -------------------------------------------------------------------------
  // Constants
  static CORAY_SIMD_INLINE vfloat zero() { return 0.0f; }
  static CORAY_SIMD_INLINE vfloat one() { return 1.0f; }
  static CORAY_SIMD_INLINE vfloat pos_inf() { return std::numeric_limits<float>::infinity(); }
  static CORAY_SIMD_INLINE vfloat neg_inf() { return -std::numeric_limits<float>::infinity(); }
  static CORAY_SIMD_INLINE vfloat nan() { return std::numeric_limits<float>::quiet_NaN(); }
  static CORAY_SIMD_INLINE vfloat step() { return 0.0f; }

  // -------------------------------------------------------------------------
  // Loads (masked: inactive lanes are 0 and not read)
  static CORAY_SIMD_INLINE vfloat load(const float* p) { return p[0]; }
  static CORAY_SIMD_INLINE vfloat loadu(const float* p) { return p[0]; }
  static CORAY_SIMD_INLINE vfloat load(const vmask1& m, const float* p) { return m.v ? p[0] : 0.0f; }
  static CORAY_SIMD_INLINE vfloat loadu(const vmask1& m, const float* p) { return m.v ? p[0] : 0.0f; }
  static CORAY_SIMD_INLINE vfloat broadcast(const float* p) { return p[0]; }

  // -------------------------------------------------------------------------
  // Element access
  CORAY_SIMD_INLINE float operator[](int) const { return v; }
};

CORAY_SIMD_INLINE void insert(vfloat1& a, int, float x) { a.v = x; }

// ---------------------------------------------------------------------------
// Stores (masked: inactive lanes are not written)
CORAY_SIMD_INLINE void store(float* p, const vfloat1& a) { p[0] = a.v; }
CORAY_SIMD_INLINE void storeu(float* p, const vfloat1& a) { p[0] = a.v; }
CORAY_SIMD_INLINE void store(const vmask1& m, float* p, const vfloat1& a) { if (m.v) p[0] = a.v; }
CORAY_SIMD_INLINE void storeu(const vmask1& m, float* p, const vfloat1& a) { if (m.v) p[0] = a.v; }

// ---------------------------------------------------------------------------
// Casts and conversions
CORAY_SIMD_INLINE vfloat1 asFloat(const vint1& a) { return std::bit_cast<float>(a.v); }
CORAY_SIMD_INLINE vint1 asInt(const vfloat1& a) { return std::bit_cast<int32_t>(a.v); }
CORAY_SIMD_INLINE vfloat1 toFloat(const vint1& a) { return static_cast<float>(a.v); }
// Truncating; NaN and values outside the int32 range give INT32_MIN (like cvttps2dq).
CORAY_SIMD_INLINE vint1 toInt(const vfloat1& a) {
  return (a.v > -2147483904.0f && a.v < 2147483648.0f) ? static_cast<int32_t>(a.v)
                                                       : std::numeric_limits<int32_t>::min();
}

// ---------------------------------------------------------------------------
// Arithmetic operators
CORAY_SIMD_INLINE vfloat1 operator+(const vfloat1& a) { return a; }
CORAY_SIMD_INLINE vfloat1 operator-(const vfloat1& a) { return -a.v; }
CORAY_SIMD_INLINE vfloat1 operator+(const vfloat1& a, const vfloat1& b) { return a.v + b.v; }
CORAY_SIMD_INLINE vfloat1 operator-(const vfloat1& a, const vfloat1& b) { return a.v - b.v; }
CORAY_SIMD_INLINE vfloat1 operator*(const vfloat1& a, const vfloat1& b) { return a.v * b.v; }
CORAY_SIMD_INLINE vfloat1 operator/(const vfloat1& a, const vfloat1& b) { return a.v / b.v; }
CORAY_SIMD_INLINE vfloat1& operator+=(vfloat1& a, const vfloat1& b) { return a = a + b; }
CORAY_SIMD_INLINE vfloat1& operator-=(vfloat1& a, const vfloat1& b) { return a = a - b; }
CORAY_SIMD_INLINE vfloat1& operator*=(vfloat1& a, const vfloat1& b) { return a = a * b; }
CORAY_SIMD_INLINE vfloat1& operator/=(vfloat1& a, const vfloat1& b) { return a = a / b; }

namespace simd_detail {
CORAY_SIMD_INLINE float copysign_float(float a, float b) {
  return std::bit_cast<float>((std::bit_cast<uint32_t>(a) & 0x7fffffffu) | (std::bit_cast<uint32_t>(b) & 0x80000000u));
}
}  // namespace simd_detail

// Plain float forms, so that unqualified calls on floats inside namespace coray pick
// these rather than being ambiguous between the vfloat<W> overloads.
CORAY_SIMD_INLINE float min(float a, float b) { return a < b ? a : b; }
CORAY_SIMD_INLINE float max(float a, float b) { return a > b ? a : b; }
CORAY_SIMD_INLINE float abs(float a) { return std::bit_cast<float>(std::bit_cast<uint32_t>(a) & 0x7fffffffu); }
CORAY_SIMD_INLINE float sqrt(float a) { return std::sqrt(a); }
CORAY_SIMD_INLINE float rcp(float a) { return 1.0f / a; }
CORAY_SIMD_INLINE float rsqrt(float a) { return 1.0f / std::sqrt(a); }
CORAY_SIMD_INLINE float floor(float a) { return std::floor(a); }
CORAY_SIMD_INLINE float ceil(float a) { return std::ceil(a); }
CORAY_SIMD_INLINE float trunc(float a) { return std::trunc(a); }
// Round to nearest, ties to even (not std::round's ties away from zero).
CORAY_SIMD_INLINE float round(float a) {
#if defined(__SSE4_1__)
  return std::nearbyint(a);  // one roundss
#else
  // |a| < 2^23: adding 2^23 rounds at integer granularity (ties to even); larger
  // magnitudes, infinities and NaN are returned as they are.
  const float m = abs(a);
  return m < 8388608.0f ? simd_detail::copysign_float((m + 8388608.0f) - 8388608.0f, a) : a;
#endif
}
CORAY_SIMD_INLINE float madd(float a, float b, float c) {
#if defined(__FMA__)
  return std::fma(a, b, c);
#else
  const float p = a * b;
  return p + c;
#endif
}
CORAY_SIMD_INLINE float msub(float a, float b, float c) { return madd(a, b, -c); }
CORAY_SIMD_INLINE float nmadd(float a, float b, float c) { return madd(-a, b, c); }

CORAY_SIMD_INLINE vfloat1 min(const vfloat1& a, const vfloat1& b) { return min(a.v, b.v); }
CORAY_SIMD_INLINE vfloat1 max(const vfloat1& a, const vfloat1& b) { return max(a.v, b.v); }
CORAY_SIMD_INLINE vfloat1 abs(const vfloat1& a) { return abs(a.v); }
CORAY_SIMD_INLINE vfloat1 sqrt(const vfloat1& a) { return std::sqrt(a.v); }
CORAY_SIMD_INLINE vfloat1 rcp(const vfloat1& a) { return 1.0f / a.v; }
CORAY_SIMD_INLINE vfloat1 rcp_fast(const vfloat1& a) { return 1.0f / a.v; }
CORAY_SIMD_INLINE vfloat1 rsqrt(const vfloat1& a) { return 1.0f / std::sqrt(a.v); }
CORAY_SIMD_INLINE vfloat1 floor(const vfloat1& a) { return std::floor(a.v); }
CORAY_SIMD_INLINE vfloat1 ceil(const vfloat1& a) { return std::ceil(a.v); }
CORAY_SIMD_INLINE vfloat1 trunc(const vfloat1& a) { return std::trunc(a.v); }
CORAY_SIMD_INLINE vfloat1 round(const vfloat1& a) { return round(a.v); }
// madd = a*b+c, msub = a*b-c, nmadd = -a*b+c, nmsub = -a*b-c
CORAY_SIMD_INLINE vfloat1 madd(const vfloat1& a, const vfloat1& b, const vfloat1& c) { return madd(a.v, b.v, c.v); }
CORAY_SIMD_INLINE vfloat1 msub(const vfloat1& a, const vfloat1& b, const vfloat1& c) { return madd(a.v, b.v, -c.v); }
CORAY_SIMD_INLINE vfloat1 nmadd(const vfloat1& a, const vfloat1& b, const vfloat1& c) { return madd(-a.v, b.v, c.v); }
CORAY_SIMD_INLINE vfloat1 nmsub(const vfloat1& a, const vfloat1& b, const vfloat1& c) { return madd(-a.v, b.v, -c.v); }

// ---------------------------------------------------------------------------
// Sign helpers
// True where the sign bit is set (so -0.0 and negative NaNs count as negative).
CORAY_SIMD_INLINE vmask1 signbit_mask(const vfloat1& a) { return std::signbit(a.v); }
// a with its sign flipped where b's sign bit is set.
CORAY_SIMD_INLINE vfloat1 xorsign(const vfloat1& a, const vfloat1& b) {
  return std::bit_cast<float>(std::bit_cast<uint32_t>(a.v) ^ (std::bit_cast<uint32_t>(b.v) & 0x80000000u));
}
// |a| with the sign bit of b.
CORAY_SIMD_INLINE vfloat1 copysign(const vfloat1& a, const vfloat1& b) {
  return std::bit_cast<float>((std::bit_cast<uint32_t>(a.v) & 0x7fffffffu) | (std::bit_cast<uint32_t>(b.v) & 0x80000000u));
}

// ---------------------------------------------------------------------------
// Comparisons (ordered: false when either is NaN, except != which is then true), select
CORAY_SIMD_INLINE vmask1 operator==(const vfloat1& a, const vfloat1& b) { return a.v == b.v; }
CORAY_SIMD_INLINE vmask1 operator!=(const vfloat1& a, const vfloat1& b) { return a.v != b.v; }
CORAY_SIMD_INLINE vmask1 operator<(const vfloat1& a, const vfloat1& b) { return a.v < b.v; }
CORAY_SIMD_INLINE vmask1 operator<=(const vfloat1& a, const vfloat1& b) { return a.v <= b.v; }
CORAY_SIMD_INLINE vmask1 operator>(const vfloat1& a, const vfloat1& b) { return a.v > b.v; }
CORAY_SIMD_INLINE vmask1 operator>=(const vfloat1& a, const vfloat1& b) { return a.v >= b.v; }
CORAY_SIMD_INLINE vmask1 isnan(const vfloat1& a) { return a.v != a.v; }
CORAY_SIMD_INLINE vmask1 isfinite(const vfloat1& a) {
  return (std::bit_cast<uint32_t>(a.v) & 0x7f800000u) != 0x7f800000u;
}
CORAY_SIMD_INLINE vfloat1 select(const vmask1& m, const vfloat1& a, const vfloat1& b) { return m.v ? a : b; }

// ---------------------------------------------------------------------------
// Reductions; the masked forms reduce over the valid lanes only and return the
// identity (+inf for min, -inf for max, 0 for add) when none is valid.
CORAY_SIMD_INLINE float reduce_min(const vfloat1& a) { return a.v; }
CORAY_SIMD_INLINE float reduce_max(const vfloat1& a) { return a.v; }
CORAY_SIMD_INLINE float reduce_add(const vfloat1& a) { return a.v; }
CORAY_SIMD_INLINE float reduce_min(const vmask1& m, const vfloat1& a) { return m.v ? a.v : std::numeric_limits<float>::infinity(); }
CORAY_SIMD_INLINE float reduce_max(const vmask1& m, const vfloat1& a) { return m.v ? a.v : -std::numeric_limits<float>::infinity(); }
CORAY_SIMD_INLINE float reduce_add(const vmask1& m, const vfloat1& a) { return m.v ? a.v : 0.0f; }

// ---------------------------------------------------------------------------
// Gather: base[index]; the masked form gives 0 in inactive lanes and reads nothing there.
CORAY_SIMD_INLINE vfloat1 gather(const float* base, const vint1& index) { return base[index.v]; }
CORAY_SIMD_INLINE vfloat1 gather(const vmask1& m, const float* base, const vint1& index) {
  return m.v ? base[index.v] : 0.0f;
}

CORAY_ISA_END
