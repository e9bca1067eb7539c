// vmask<16> for AVX-512F: a 16-bit opmask (__mmask16), bit i = lane i.
#pragma once

#include "varying.h"

#include <immintrin.h>

CORAY_ISA_BEGIN

template <> struct vmask<16> {
  __mmask16 v;

  // -------------------------------------------------------------------------
  // Constructors / casts
  vmask() = default;
  // From the opmask bits (the struct is constructed from intrinsic results this way).
  static CORAY_SIMD_INLINE vmask from_kmask(__mmask16 k) { vmask m; m.v = k; return m; }
  CORAY_SIMD_INLINE vmask(bool b) : v(static_cast<__mmask16>(b ? 0xffff : 0)) {}

  // -------------------------------------------------------------------------
  // Constants
  // Lane i is set where bit i of bits is set (higher bits ignored).
  static CORAY_SIMD_INLINE vmask from_bits(uint32_t bits) { return from_kmask(static_cast<__mmask16>(bits & 0xffffu)); }

  // -------------------------------------------------------------------------
  // Element access
  CORAY_SIMD_INLINE bool operator[](int i) const { return (v >> i) & 1; }
};

CORAY_SIMD_INLINE void insert(vmask16& m, int i, bool b) {
  const unsigned bit = 1u << i;
  m.v = static_cast<__mmask16>(b ? (m.v | bit) : (m.v & ~bit));
}

namespace simd_detail {
CORAY_SIMD_INLINE vmask16 k16(unsigned k) { return vmask16::from_kmask(static_cast<__mmask16>(k)); }
}  // namespace simd_detail

// ---------------------------------------------------------------------------
// Operators
CORAY_SIMD_INLINE vmask16 operator!(const vmask16& a) { return simd_detail::k16(~a.v & 0xffffu); }
CORAY_SIMD_INLINE vmask16 operator&(const vmask16& a, const vmask16& b) { return simd_detail::k16(a.v & b.v); }
CORAY_SIMD_INLINE vmask16 operator|(const vmask16& a, const vmask16& b) { return simd_detail::k16(a.v | b.v); }
CORAY_SIMD_INLINE vmask16 operator^(const vmask16& a, const vmask16& b) { return simd_detail::k16(a.v ^ b.v); }
// andnot(a, b) = !a & b
CORAY_SIMD_INLINE vmask16 andnot(const vmask16& a, const vmask16& b) { return simd_detail::k16(~a.v & b.v & 0xffffu); }
CORAY_SIMD_INLINE vmask16& operator&=(vmask16& a, const vmask16& b) { return a = a & b; }
CORAY_SIMD_INLINE vmask16& operator|=(vmask16& a, const vmask16& b) { return a = a | b; }
CORAY_SIMD_INLINE vmask16& operator^=(vmask16& a, const vmask16& b) { return a = a ^ b; }
CORAY_SIMD_INLINE vmask16 operator==(const vmask16& a, const vmask16& b) { return simd_detail::k16(~(a.v ^ b.v) & 0xffffu); }
CORAY_SIMD_INLINE vmask16 operator!=(const vmask16& a, const vmask16& b) { return simd_detail::k16(a.v ^ b.v); }

// ---------------------------------------------------------------------------
// Select
CORAY_SIMD_INLINE vmask16 select(const vmask16& m, const vmask16& a, const vmask16& b) {
  return simd_detail::k16((m.v & a.v) | (~m.v & b.v & 0xffffu));
}

// ---------------------------------------------------------------------------
// Reductions
CORAY_SIMD_INLINE uint32_t movemask(const vmask16& m) { return static_cast<uint32_t>(m.v); }
CORAY_SIMD_INLINE bool any(const vmask16& m) { return m.v != 0; }
CORAY_SIMD_INLINE bool all(const vmask16& m) { return m.v == 0xffff; }
CORAY_SIMD_INLINE bool none(const vmask16& m) { return m.v == 0; }
CORAY_SIMD_INLINE int popcount(const vmask16& m) { return __builtin_popcount(movemask(m)); }
// Index of the first set lane; precondition any(m).
CORAY_SIMD_INLINE int bsf(const vmask16& m) { return __builtin_ctz(movemask(m)); }
// Masked forms: valid first; all(valid, m) is true when every valid lane has m set.
CORAY_SIMD_INLINE bool any(const vmask16& valid, const vmask16& m) { return any(valid & m); }
CORAY_SIMD_INLINE bool all(const vmask16& valid, const vmask16& m) { return none(andnot(m, valid)); }
CORAY_SIMD_INLINE bool none(const vmask16& valid, const vmask16& m) { return none(valid & m); }
CORAY_SIMD_INLINE int popcount(const vmask16& valid, const vmask16& m) { return popcount(valid & m); }

CORAY_ISA_END
