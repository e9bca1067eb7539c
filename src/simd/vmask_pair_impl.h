// vmask<CORAY_PW> as a pair of native vmask<CORAY_PW / 2> halves (lanes 0..W/2-1 in lo).
// Not a standalone header: included by vmask8_sse4.h (W = 8) and vmask16_avx2.h
// (W = 16) with CORAY_PW defined; no include guard on purpose.
#ifndef CORAY_PW
#error "vmask_pair_impl.h is included by the vmask<W> pair headers only"
#endif
#define CORAY_HW (CORAY_PW / 2)

CORAY_ISA_BEGIN

template <> struct vmask<CORAY_PW> {
  vmask<CORAY_HW> lo, hi;

  // -------------------------------------------------------------------------
  // Constructors / casts
  vmask() = default;
  CORAY_SIMD_INLINE vmask(bool b) : lo(b), hi(b) {}
  CORAY_SIMD_INLINE vmask(const vmask<CORAY_HW>& l, const vmask<CORAY_HW>& h) : lo(l), hi(h) {}

  // -------------------------------------------------------------------------
  // Constants
  // Lane i is set where bit i of bits is set (higher bits ignored).
  static CORAY_SIMD_INLINE vmask from_bits(uint32_t bits) {
    return vmask(vmask<CORAY_HW>::from_bits(bits), vmask<CORAY_HW>::from_bits(bits >> CORAY_HW));
  }

  // -------------------------------------------------------------------------
  // Element access
  CORAY_SIMD_INLINE bool operator[](int i) const { return i < CORAY_HW ? lo[i] : hi[i - CORAY_HW]; }
};

CORAY_SIMD_INLINE void insert(vmask<CORAY_PW>& m, int i, bool b) {
  if (i < CORAY_HW) insert(m.lo, i, b); else insert(m.hi, i - CORAY_HW, b);
}

// ---------------------------------------------------------------------------
// Operators
#define CORAY_PAIR_MASK_BINOP(op) \
  CORAY_SIMD_INLINE vmask<CORAY_PW> op(const vmask<CORAY_PW>& a, const vmask<CORAY_PW>& b) { \
    return vmask<CORAY_PW>(op(a.lo, b.lo), op(a.hi, b.hi)); }
CORAY_PAIR_MASK_BINOP(operator&)
CORAY_PAIR_MASK_BINOP(operator|)
CORAY_PAIR_MASK_BINOP(operator^)
CORAY_PAIR_MASK_BINOP(operator==)
CORAY_PAIR_MASK_BINOP(operator!=)
// andnot(a, b) = !a & b
CORAY_PAIR_MASK_BINOP(andnot)
#undef CORAY_PAIR_MASK_BINOP
CORAY_SIMD_INLINE vmask<CORAY_PW> operator!(const vmask<CORAY_PW>& a) { return vmask<CORAY_PW>(!a.lo, !a.hi); }
CORAY_SIMD_INLINE vmask<CORAY_PW>& operator&=(vmask<CORAY_PW>& a, const vmask<CORAY_PW>& b) { return a = a & b; }
CORAY_SIMD_INLINE vmask<CORAY_PW>& operator|=(vmask<CORAY_PW>& a, const vmask<CORAY_PW>& b) { return a = a | b; }
CORAY_SIMD_INLINE vmask<CORAY_PW>& operator^=(vmask<CORAY_PW>& a, const vmask<CORAY_PW>& b) { return a = a ^ b; }

// ---------------------------------------------------------------------------
// Select
CORAY_SIMD_INLINE vmask<CORAY_PW> select(const vmask<CORAY_PW>& m, const vmask<CORAY_PW>& a, const vmask<CORAY_PW>& b) {
  return vmask<CORAY_PW>(select(m.lo, a.lo, b.lo), select(m.hi, a.hi, b.hi));
}

// ---------------------------------------------------------------------------
// Reductions
CORAY_SIMD_INLINE uint32_t movemask(const vmask<CORAY_PW>& m) { return movemask(m.lo) | (movemask(m.hi) << CORAY_HW); }
CORAY_SIMD_INLINE bool any(const vmask<CORAY_PW>& m) { return any(m.lo | m.hi); }
CORAY_SIMD_INLINE bool all(const vmask<CORAY_PW>& m) { return all(m.lo & m.hi); }
CORAY_SIMD_INLINE bool none(const vmask<CORAY_PW>& m) { return none(m.lo | m.hi); }
CORAY_SIMD_INLINE int popcount(const vmask<CORAY_PW>& m) { return __builtin_popcount(movemask(m)); }
// Index of the first set lane; precondition any(m).
CORAY_SIMD_INLINE int bsf(const vmask<CORAY_PW>& m) { return __builtin_ctz(movemask(m)); }
// Masked forms: valid first; all(valid, m) is true when every valid lane has m set.
CORAY_SIMD_INLINE bool any(const vmask<CORAY_PW>& valid, const vmask<CORAY_PW>& m) { return any(valid & m); }
CORAY_SIMD_INLINE bool all(const vmask<CORAY_PW>& valid, const vmask<CORAY_PW>& m) { return none(andnot(m, valid)); }
CORAY_SIMD_INLINE bool none(const vmask<CORAY_PW>& valid, const vmask<CORAY_PW>& m) { return none(valid & m); }
CORAY_SIMD_INLINE int popcount(const vmask<CORAY_PW>& valid, const vmask<CORAY_PW>& m) { return popcount(valid & m); }

CORAY_ISA_END

#undef CORAY_HW
