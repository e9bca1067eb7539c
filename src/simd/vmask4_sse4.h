// vmask<4> for SSE4.1/4.2 (also used by the AVX2 and AVX-512 translation units):
// four 32-bit lanes, each all ones (true) or all zeros (false), held as __m128.
#pragma once

#include "varying.h"

#include <immintrin.h>

CORAY_ISA_BEGIN

template <> struct vmask<4> {
  __m128 v;

  // -------------------------------------------------------------------------
  // Constructors / casts
  vmask() = default;
  CORAY_SIMD_INLINE vmask(__m128 a) : v(a) {}
  CORAY_SIMD_INLINE vmask(__m128i a) : v(_mm_castsi128_ps(a)) {}
  CORAY_SIMD_INLINE vmask(bool b) : v(_mm_castsi128_ps(_mm_set1_epi32(-static_cast<int>(b)))) {}
  CORAY_SIMD_INLINE vmask(bool a, bool b, bool c, bool d)
      : v(_mm_castsi128_ps(_mm_setr_epi32(-static_cast<int>(a), -static_cast<int>(b),
                                          -static_cast<int>(c), -static_cast<int>(d)))) {}
  CORAY_SIMD_INLINE __m128i vi() const { return _mm_castps_si128(v); }

  // -------------------------------------------------------------------------
  // Constants
  // Lane i is set where bit i of bits is set (higher bits ignored).
  static CORAY_SIMD_INLINE vmask from_bits(uint32_t bits) {
    const __m128i sel = _mm_setr_epi32(1, 2, 4, 8);
    return _mm_cmpeq_epi32(_mm_and_si128(_mm_set1_epi32(static_cast<int>(bits)), sel), sel);
  }

  // -------------------------------------------------------------------------
  // Element access
  CORAY_SIMD_INLINE bool operator[](int i) const { return (_mm_movemask_ps(v) >> i) & 1; }
};

CORAY_SIMD_INLINE void insert(vmask4& m, int i, bool b) {
  const vmask4 lane = vmask4::from_bits(1u << i);
  m.v = b ? _mm_or_ps(m.v, lane.v) : _mm_andnot_ps(lane.v, m.v);
}

// ---------------------------------------------------------------------------
// Operators
CORAY_SIMD_INLINE vmask4 operator!(const vmask4& a) { return _mm_xor_ps(a.v, _mm_castsi128_ps(_mm_set1_epi32(-1))); }
CORAY_SIMD_INLINE vmask4 operator&(const vmask4& a, const vmask4& b) { return _mm_and_ps(a.v, b.v); }
CORAY_SIMD_INLINE vmask4 operator|(const vmask4& a, const vmask4& b) { return _mm_or_ps(a.v, b.v); }
CORAY_SIMD_INLINE vmask4 operator^(const vmask4& a, const vmask4& b) { return _mm_xor_ps(a.v, b.v); }
// andnot(a, b) = !a & b
CORAY_SIMD_INLINE vmask4 andnot(const vmask4& a, const vmask4& b) { return _mm_andnot_ps(a.v, b.v); }
CORAY_SIMD_INLINE vmask4& operator&=(vmask4& a, const vmask4& b) { return a = a & b; }
CORAY_SIMD_INLINE vmask4& operator|=(vmask4& a, const vmask4& b) { return a = a | b; }
CORAY_SIMD_INLINE vmask4& operator^=(vmask4& a, const vmask4& b) { return a = a ^ b; }
CORAY_SIMD_INLINE vmask4 operator==(const vmask4& a, const vmask4& b) { return _mm_cmpeq_epi32(a.vi(), b.vi()); }
CORAY_SIMD_INLINE vmask4 operator!=(const vmask4& a, const vmask4& b) { return _mm_xor_ps(a.v, b.v); }

// ---------------------------------------------------------------------------
// Select
CORAY_SIMD_INLINE vmask4 select(const vmask4& m, const vmask4& a, const vmask4& b) { return _mm_blendv_ps(b.v, a.v, m.v); }

// ---------------------------------------------------------------------------
// Reductions
CORAY_SIMD_INLINE uint32_t movemask(const vmask4& m) { return static_cast<uint32_t>(_mm_movemask_ps(m.v)); }
CORAY_SIMD_INLINE bool any(const vmask4& m) { return _mm_movemask_ps(m.v) != 0; }
CORAY_SIMD_INLINE bool all(const vmask4& m) { return _mm_movemask_ps(m.v) == 0xf; }
CORAY_SIMD_INLINE bool none(const vmask4& m) { return _mm_movemask_ps(m.v) == 0; }
CORAY_SIMD_INLINE int popcount(const vmask4& m) { return __builtin_popcount(movemask(m)); }
// Index of the first set lane; precondition any(m).
CORAY_SIMD_INLINE int bsf(const vmask4& m) { return __builtin_ctz(movemask(m)); }
// Masked forms: valid first; all(valid, m) is true when every valid lane has m set.
CORAY_SIMD_INLINE bool any(const vmask4& valid, const vmask4& m) { return any(valid & m); }
CORAY_SIMD_INLINE bool all(const vmask4& valid, const vmask4& m) { return none(andnot(m, valid)); }
CORAY_SIMD_INLINE bool none(const vmask4& valid, const vmask4& m) { return none(valid & m); }
CORAY_SIMD_INLINE int popcount(const vmask4& valid, const vmask4& m) { return popcount(valid & m); }

CORAY_ISA_END
