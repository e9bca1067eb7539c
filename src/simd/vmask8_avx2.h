// vmask<8> for AVX2 (also used by the AVX-512 translation units): eight 32-bit lanes,
// each all ones (true) or all zeros (false), held as __m256.
#pragma once

#include "vmask4_sse4.h"

CORAY_ISA_BEGIN

template <> struct vmask<8> {
  __m256 v;

  // -------------------------------------------------------------------------
  // Constructors / casts
  vmask() = default;
  CORAY_SIMD_INLINE vmask(__m256 a) : v(a) {}
  CORAY_SIMD_INLINE vmask(__m256i a) : v(_mm256_castsi256_ps(a)) {}
  CORAY_SIMD_INLINE vmask(bool b) : v(_mm256_castsi256_ps(_mm256_set1_epi32(-static_cast<int>(b)))) {}
  // Concatenation of two 4-lane masks (lanes 0..3, then 4..7).
  CORAY_SIMD_INLINE vmask(const vmask4& lo, const vmask4& hi) : v(_mm256_insertf128_ps(_mm256_castps128_ps256(lo.v), hi.v, 1)) {}
  CORAY_SIMD_INLINE __m256i vi() const { return _mm256_castps_si256(v); }

  // -------------------------------------------------------------------------
  // Constants
  // Lane i is set where bit i of bits is set (higher bits ignored).
  static CORAY_SIMD_INLINE vmask from_bits(uint32_t bits) {
    const __m256i sel = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    return _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(static_cast<int>(bits)), sel), sel);
  }

  // -------------------------------------------------------------------------
  // Element access
  CORAY_SIMD_INLINE bool operator[](int i) const { return (_mm256_movemask_ps(v) >> i) & 1; }
};

CORAY_SIMD_INLINE void insert(vmask8& m, int i, bool b) {
  const vmask8 lane = vmask8::from_bits(1u << i);
  m.v = b ? _mm256_or_ps(m.v, lane.v) : _mm256_andnot_ps(lane.v, m.v);
}

// ---------------------------------------------------------------------------
// Operators
CORAY_SIMD_INLINE vmask8 operator!(const vmask8& a) { return _mm256_xor_ps(a.v, _mm256_castsi256_ps(_mm256_set1_epi32(-1))); }
CORAY_SIMD_INLINE vmask8 operator&(const vmask8& a, const vmask8& b) { return _mm256_and_ps(a.v, b.v); }
CORAY_SIMD_INLINE vmask8 operator|(const vmask8& a, const vmask8& b) { return _mm256_or_ps(a.v, b.v); }
CORAY_SIMD_INLINE vmask8 operator^(const vmask8& a, const vmask8& b) { return _mm256_xor_ps(a.v, b.v); }
// andnot(a, b) = !a & b
CORAY_SIMD_INLINE vmask8 andnot(const vmask8& a, const vmask8& b) { return _mm256_andnot_ps(a.v, b.v); }
CORAY_SIMD_INLINE vmask8& operator&=(vmask8& a, const vmask8& b) { return a = a & b; }
CORAY_SIMD_INLINE vmask8& operator|=(vmask8& a, const vmask8& b) { return a = a | b; }
CORAY_SIMD_INLINE vmask8& operator^=(vmask8& a, const vmask8& b) { return a = a ^ b; }
CORAY_SIMD_INLINE vmask8 operator==(const vmask8& a, const vmask8& b) { return _mm256_cmpeq_epi32(a.vi(), b.vi()); }
CORAY_SIMD_INLINE vmask8 operator!=(const vmask8& a, const vmask8& b) { return _mm256_xor_ps(a.v, b.v); }

// ---------------------------------------------------------------------------
// Select
CORAY_SIMD_INLINE vmask8 select(const vmask8& m, const vmask8& a, const vmask8& b) { return _mm256_blendv_ps(b.v, a.v, m.v); }

// ---------------------------------------------------------------------------
// Reductions
CORAY_SIMD_INLINE uint32_t movemask(const vmask8& m) { return static_cast<uint32_t>(_mm256_movemask_ps(m.v)); }
CORAY_SIMD_INLINE bool any(const vmask8& m) { return _mm256_movemask_ps(m.v) != 0; }
CORAY_SIMD_INLINE bool all(const vmask8& m) { return _mm256_movemask_ps(m.v) == 0xff; }
CORAY_SIMD_INLINE bool none(const vmask8& m) { return _mm256_movemask_ps(m.v) == 0; }
CORAY_SIMD_INLINE int popcount(const vmask8& m) { return __builtin_popcount(movemask(m)); }
// Index of the first set lane; precondition any(m).
CORAY_SIMD_INLINE int bsf(const vmask8& m) { return __builtin_ctz(movemask(m)); }
// Masked forms: valid first; all(valid, m) is true when every valid lane has m set.
CORAY_SIMD_INLINE bool any(const vmask8& valid, const vmask8& m) { return any(valid & m); }
CORAY_SIMD_INLINE bool all(const vmask8& valid, const vmask8& m) { return none(andnot(m, valid)); }
CORAY_SIMD_INLINE bool none(const vmask8& valid, const vmask8& m) { return none(valid & m); }
CORAY_SIMD_INLINE int popcount(const vmask8& valid, const vmask8& m) { return popcount(valid & m); }

CORAY_ISA_END
