// vint<1>: scalar int32 (the reference for the wider vint<W>). Arithmetic wraps
// modulo 2^32 like the SIMD forms (computed in uint32_t, no signed overflow).
// Shift counts outside 0..31 give what the SIMD forms give: 0 for << and srl, the
// sign fill for >>.
#pragma once

#include "vmask1.h"

CORAY_ISA_BEGIN

template <> struct vint<1> {
  int32_t v;

  // -------------------------------------------------------------------------
  // Constructors / casts
  vint() = default;
  CORAY_SIMD_INLINE constexpr vint(int32_t i) : v(i) {}

  // -------------------------------------------------------------------------
  // Constants
  static CORAY_SIMD_INLINE vint zero() { return 0; }
  static CORAY_SIMD_INLINE vint one() { return 1; }
  static CORAY_SIMD_INLINE vint step() { return 0; }

  // -------------------------------------------------------------------------
  // Loads
  static CORAY_SIMD_INLINE vint load(const int32_t* p) { return p[0]; }
  static CORAY_SIMD_INLINE vint loadu(const int32_t* p) { return p[0]; }
  static CORAY_SIMD_INLINE vint load(const vmask1& m, const int32_t* p) { return m.v ? p[0] : 0; }
  static CORAY_SIMD_INLINE vint loadu(const vmask1& m, const int32_t* p) { return m.v ? p[0] : 0; }
  static CORAY_SIMD_INLINE vint broadcast(const int32_t* p) { return p[0]; }

  // -------------------------------------------------------------------------
  // Element access
  CORAY_SIMD_INLINE int32_t operator[](int) const { return v; }
};

CORAY_SIMD_INLINE void insert(vint1& a, int, int32_t x) { a.v = x; }

// ---------------------------------------------------------------------------
// Stores
CORAY_SIMD_INLINE void store(int32_t* p, const vint1& a) { p[0] = a.v; }
CORAY_SIMD_INLINE void storeu(int32_t* p, const vint1& a) { p[0] = a.v; }
CORAY_SIMD_INLINE void store(const vmask1& m, int32_t* p, const vint1& a) { if (m.v) p[0] = a.v; }
CORAY_SIMD_INLINE void storeu(const vmask1& m, int32_t* p, const vint1& a) { if (m.v) p[0] = a.v; }

// ---------------------------------------------------------------------------
// Operators
namespace simd_detail {
CORAY_SIMD_INLINE uint32_t u32(const vint1& a) { return static_cast<uint32_t>(a.v); }
CORAY_SIMD_INLINE int32_t s32(uint32_t a) { return static_cast<int32_t>(a); }
}  // namespace simd_detail

CORAY_SIMD_INLINE vint1 operator+(const vint1& a) { return a; }
CORAY_SIMD_INLINE vint1 operator-(const vint1& a) { return simd_detail::s32(0u - simd_detail::u32(a)); }
CORAY_SIMD_INLINE vint1 operator+(const vint1& a, const vint1& b) { return simd_detail::s32(simd_detail::u32(a) + simd_detail::u32(b)); }
CORAY_SIMD_INLINE vint1 operator-(const vint1& a, const vint1& b) { return simd_detail::s32(simd_detail::u32(a) - simd_detail::u32(b)); }
CORAY_SIMD_INLINE vint1 operator*(const vint1& a, const vint1& b) { return simd_detail::s32(simd_detail::u32(a) * simd_detail::u32(b)); }
CORAY_SIMD_INLINE vint1 operator&(const vint1& a, const vint1& b) { return a.v & b.v; }
CORAY_SIMD_INLINE vint1 operator|(const vint1& a, const vint1& b) { return a.v | b.v; }
CORAY_SIMD_INLINE vint1 operator^(const vint1& a, const vint1& b) { return a.v ^ b.v; }
CORAY_SIMD_INLINE vint1 operator~(const vint1& a) { return ~a.v; }
// andnot(a, b) = ~a & b
CORAY_SIMD_INLINE vint1 andnot(const vint1& a, const vint1& b) { return ~a.v & b.v; }
CORAY_SIMD_INLINE vint1 operator<<(const vint1& a, int n) {
  return static_cast<unsigned>(n) > 31u ? 0 : simd_detail::s32(simd_detail::u32(a) << n);
}
// Arithmetic shift right.
CORAY_SIMD_INLINE vint1 operator>>(const vint1& a, int n) {
  return static_cast<unsigned>(n) > 31u ? (a.v < 0 ? -1 : 0) : (a.v >> n);
}
// Logical shift right.
CORAY_SIMD_INLINE vint1 srl(const vint1& a, int n) {
  return static_cast<unsigned>(n) > 31u ? 0 : simd_detail::s32(simd_detail::u32(a) >> n);
}

CORAY_SIMD_INLINE vint1& operator+=(vint1& a, const vint1& b) { return a = a + b; }
CORAY_SIMD_INLINE vint1& operator-=(vint1& a, const vint1& b) { return a = a - b; }
CORAY_SIMD_INLINE vint1& operator*=(vint1& a, const vint1& b) { return a = a * b; }
CORAY_SIMD_INLINE vint1& operator&=(vint1& a, const vint1& b) { return a = a & b; }
CORAY_SIMD_INLINE vint1& operator|=(vint1& a, const vint1& b) { return a = a | b; }
CORAY_SIMD_INLINE vint1& operator^=(vint1& a, const vint1& b) { return a = a ^ b; }
CORAY_SIMD_INLINE vint1& operator<<=(vint1& a, int n) { return a = a << n; }
CORAY_SIMD_INLINE vint1& operator>>=(vint1& a, int n) { return a = a >> n; }

// Plain int forms, so that unqualified min/max/abs on ints inside namespace coray
// are not ambiguous between the vint<W> overloads.
CORAY_SIMD_INLINE int32_t min(int32_t a, int32_t b) { return a < b ? a : b; }
CORAY_SIMD_INLINE int32_t max(int32_t a, int32_t b) { return a < b ? b : a; }
CORAY_SIMD_INLINE vint1 min(const vint1& a, const vint1& b) { return a.v < b.v ? a : b; }
CORAY_SIMD_INLINE vint1 max(const vint1& a, const vint1& b) { return a.v < b.v ? b : a; }

// ---------------------------------------------------------------------------
// Comparisons, select
CORAY_SIMD_INLINE vmask1 operator==(const vint1& a, const vint1& b) { return a.v == b.v; }
CORAY_SIMD_INLINE vmask1 operator!=(const vint1& a, const vint1& b) { return a.v != b.v; }
CORAY_SIMD_INLINE vmask1 operator<(const vint1& a, const vint1& b) { return a.v < b.v; }
CORAY_SIMD_INLINE vmask1 operator<=(const vint1& a, const vint1& b) { return a.v <= b.v; }
CORAY_SIMD_INLINE vmask1 operator>(const vint1& a, const vint1& b) { return a.v > b.v; }
CORAY_SIMD_INLINE vmask1 operator>=(const vint1& a, const vint1& b) { return a.v >= b.v; }
CORAY_SIMD_INLINE vint1 select(const vmask1& m, const vint1& a, const vint1& b) { return m.v ? a : b; }

// ---------------------------------------------------------------------------
// Reductions (reduce_add wraps modulo 2^32)
CORAY_SIMD_INLINE int32_t reduce_add(const vint1& a) { return a.v; }
CORAY_SIMD_INLINE int32_t reduce_min(const vint1& a) { return a.v; }
CORAY_SIMD_INLINE int32_t reduce_max(const vint1& a) { return a.v; }

// ---------------------------------------------------------------------------
// Gather: base[index]; the masked form gives 0 in inactive lanes and reads nothing there.
CORAY_SIMD_INLINE vint1 gather(const int32_t* base, const vint1& index) { return base[index.v]; }
CORAY_SIMD_INLINE vint1 gather(const vmask1& m, const int32_t* base, const vint1& index) {
  return m.v ? base[index.v] : 0;
}

CORAY_ISA_END
