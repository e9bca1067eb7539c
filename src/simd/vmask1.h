// vmask<1>: scalar mask (a bool), the reference for the wider vmask<W>.
#pragma once

#include "varying.h"

CORAY_ISA_BEGIN

template <> struct vmask<1> {
  bool v;

  // -------------------------------------------------------------------------
  // Constructors / casts
  vmask() = default;
  CORAY_SIMD_INLINE constexpr vmask(bool b) : v(b) {}

  // -------------------------------------------------------------------------
  // Constants
  static CORAY_SIMD_INLINE vmask from_bits(uint32_t bits) { return vmask((bits & 1u) != 0); }

  // -------------------------------------------------------------------------
  // Element access
  CORAY_SIMD_INLINE bool operator[](int) const { return v; }
};

CORAY_SIMD_INLINE void insert(vmask1& m, int, bool b) { m.v = b; }

// ---------------------------------------------------------------------------
// Operators
CORAY_SIMD_INLINE vmask1 operator!(const vmask1& a) { return !a.v; }
CORAY_SIMD_INLINE vmask1 operator&(const vmask1& a, const vmask1& b) { return a.v && b.v; }
CORAY_SIMD_INLINE vmask1 operator|(const vmask1& a, const vmask1& b) { return a.v || b.v; }
CORAY_SIMD_INLINE vmask1 operator^(const vmask1& a, const vmask1& b) { return a.v != b.v; }
CORAY_SIMD_INLINE vmask1 andnot(const vmask1& a, const vmask1& b) { return !a.v && b.v; }
CORAY_SIMD_INLINE vmask1& operator&=(vmask1& a, const vmask1& b) { return a = a & b; }
CORAY_SIMD_INLINE vmask1& operator|=(vmask1& a, const vmask1& b) { return a = a | b; }
CORAY_SIMD_INLINE vmask1& operator^=(vmask1& a, const vmask1& b) { return a = a ^ b; }
CORAY_SIMD_INLINE vmask1 operator==(const vmask1& a, const vmask1& b) { return a.v == b.v; }
CORAY_SIMD_INLINE vmask1 operator!=(const vmask1& a, const vmask1& b) { return a.v != b.v; }

// ---------------------------------------------------------------------------
// Select
CORAY_SIMD_INLINE vmask1 select(const vmask1& m, const vmask1& a, const vmask1& b) { return m.v ? a : b; }

// ---------------------------------------------------------------------------
// Reductions
CORAY_SIMD_INLINE uint32_t movemask(const vmask1& m) { return m.v ? 1u : 0u; }
CORAY_SIMD_INLINE bool any(const vmask1& m) { return m.v; }
CORAY_SIMD_INLINE bool all(const vmask1& m) { return m.v; }
CORAY_SIMD_INLINE bool none(const vmask1& m) { return !m.v; }
CORAY_SIMD_INLINE int popcount(const vmask1& m) { return m.v ? 1 : 0; }
// Index of the first set lane; precondition any(m).
CORAY_SIMD_INLINE int bsf(const vmask1&) { return 0; }
// Masked forms: valid first; all(valid, m) is true when every valid lane has m set.
CORAY_SIMD_INLINE bool any(const vmask1& valid, const vmask1& m) { return valid.v && m.v; }
CORAY_SIMD_INLINE bool all(const vmask1& valid, const vmask1& m) { return !valid.v || m.v; }
CORAY_SIMD_INLINE bool none(const vmask1& valid, const vmask1& m) { return !(valid.v && m.v); }
CORAY_SIMD_INLINE int popcount(const vmask1& valid, const vmask1& m) { return (valid.v && m.v) ? 1 : 0; }

CORAY_ISA_END
