// vint<CORAY_PW> as a pair of native vint<CORAY_PW / 2> halves (lanes 0..W/2-1 in lo).
// Not a standalone header: included by vint8_sse4.h (W = 8) and vint16_avx2.h
// (W = 16) with CORAY_PW defined; no include guard on purpose.
#ifndef CORAY_PW
#error "vint_pair_impl.h is included by the vint<W> pair headers only"
#endif
#define CORAY_HW (CORAY_PW / 2)

CORAY_ISA_BEGIN

template <> struct vint<CORAY_PW> {
  vint<CORAY_HW> lo, hi;

  // -------------------------------------------------------------------------
  // Constructors / casts
  vint() = default;
  CORAY_SIMD_INLINE vint(int32_t i) : lo(i), hi(i) {}
  CORAY_SIMD_INLINE vint(const vint<CORAY_HW>& l, const vint<CORAY_HW>& h) : lo(l), hi(h) {}

  // -------------------------------------------------------------------------
  // Constants
  static CORAY_SIMD_INLINE vint zero() { return vint(vint<CORAY_HW>::zero(), vint<CORAY_HW>::zero()); }
  static CORAY_SIMD_INLINE vint one() { return vint(vint<CORAY_HW>::one(), vint<CORAY_HW>::one()); }
  static CORAY_SIMD_INLINE vint step() {
    return vint(vint<CORAY_HW>::step(), vint<CORAY_HW>::step() + vint<CORAY_HW>(CORAY_HW));
  }

  // -------------------------------------------------------------------------
  // Loads (load: aligned to 4*W bytes; masked: inactive lanes are 0 and not read)
  static CORAY_SIMD_INLINE vint load(const int32_t* p) { return vint(vint<CORAY_HW>::load(p), vint<CORAY_HW>::load(p + CORAY_HW)); }
  static CORAY_SIMD_INLINE vint loadu(const int32_t* p) { return vint(vint<CORAY_HW>::loadu(p), vint<CORAY_HW>::loadu(p + CORAY_HW)); }
  static CORAY_SIMD_INLINE vint load(const vmask<CORAY_PW>& m, const int32_t* p) {
    return vint(vint<CORAY_HW>::load(m.lo, p), vint<CORAY_HW>::load(m.hi, p + CORAY_HW));
  }
  static CORAY_SIMD_INLINE vint loadu(const vmask<CORAY_PW>& m, const int32_t* p) {
    return vint(vint<CORAY_HW>::loadu(m.lo, p), vint<CORAY_HW>::loadu(m.hi, p + CORAY_HW));
  }
  static CORAY_SIMD_INLINE vint broadcast(const int32_t* p) { return vint(*p); }

  // -------------------------------------------------------------------------
  // Element access
  CORAY_SIMD_INLINE int32_t operator[](int i) const { return i < CORAY_HW ? lo[i] : hi[i - CORAY_HW]; }
};

CORAY_SIMD_INLINE void insert(vint<CORAY_PW>& a, int i, int32_t x) {
  if (i < CORAY_HW) insert(a.lo, i, x); else insert(a.hi, i - CORAY_HW, x);
}

// ---------------------------------------------------------------------------
// Stores (store: aligned to 4*W bytes; masked: inactive lanes are not written)
CORAY_SIMD_INLINE void store(int32_t* p, const vint<CORAY_PW>& a) { store(p, a.lo); store(p + CORAY_HW, a.hi); }
CORAY_SIMD_INLINE void storeu(int32_t* p, const vint<CORAY_PW>& a) { storeu(p, a.lo); storeu(p + CORAY_HW, a.hi); }
CORAY_SIMD_INLINE void store(const vmask<CORAY_PW>& m, int32_t* p, const vint<CORAY_PW>& a) {
  store(m.lo, p, a.lo); store(m.hi, p + CORAY_HW, a.hi);
}
CORAY_SIMD_INLINE void storeu(const vmask<CORAY_PW>& m, int32_t* p, const vint<CORAY_PW>& a) {
  storeu(m.lo, p, a.lo); storeu(m.hi, p + CORAY_HW, a.hi);
}

// ---------------------------------------------------------------------------
// Operators
#define CORAY_PAIR_INT_BINOP(R, op) \
  CORAY_SIMD_INLINE R op(const vint<CORAY_PW>& a, const vint<CORAY_PW>& b) { return R(op(a.lo, b.lo), op(a.hi, b.hi)); }
CORAY_PAIR_INT_BINOP(vint<CORAY_PW>, operator+)
CORAY_PAIR_INT_BINOP(vint<CORAY_PW>, operator-)
CORAY_PAIR_INT_BINOP(vint<CORAY_PW>, operator*)
CORAY_PAIR_INT_BINOP(vint<CORAY_PW>, operator&)
CORAY_PAIR_INT_BINOP(vint<CORAY_PW>, operator|)
CORAY_PAIR_INT_BINOP(vint<CORAY_PW>, operator^)
// andnot(a, b) = ~a & b
CORAY_PAIR_INT_BINOP(vint<CORAY_PW>, andnot)
CORAY_PAIR_INT_BINOP(vint<CORAY_PW>, min)
CORAY_PAIR_INT_BINOP(vint<CORAY_PW>, max)
CORAY_PAIR_INT_BINOP(vmask<CORAY_PW>, operator==)
CORAY_PAIR_INT_BINOP(vmask<CORAY_PW>, operator!=)
CORAY_PAIR_INT_BINOP(vmask<CORAY_PW>, operator<)
CORAY_PAIR_INT_BINOP(vmask<CORAY_PW>, operator<=)
CORAY_PAIR_INT_BINOP(vmask<CORAY_PW>, operator>)
CORAY_PAIR_INT_BINOP(vmask<CORAY_PW>, operator>=)
#undef CORAY_PAIR_INT_BINOP
CORAY_SIMD_INLINE vint<CORAY_PW> operator+(const vint<CORAY_PW>& a) { return a; }
CORAY_SIMD_INLINE vint<CORAY_PW> operator-(const vint<CORAY_PW>& a) { return vint<CORAY_PW>(-a.lo, -a.hi); }
CORAY_SIMD_INLINE vint<CORAY_PW> operator~(const vint<CORAY_PW>& a) { return vint<CORAY_PW>(~a.lo, ~a.hi); }
CORAY_SIMD_INLINE vint<CORAY_PW> operator<<(const vint<CORAY_PW>& a, int n) { return vint<CORAY_PW>(a.lo << n, a.hi << n); }
// Arithmetic shift right.
CORAY_SIMD_INLINE vint<CORAY_PW> operator>>(const vint<CORAY_PW>& a, int n) { return vint<CORAY_PW>(a.lo >> n, a.hi >> n); }
// Logical shift right.
CORAY_SIMD_INLINE vint<CORAY_PW> srl(const vint<CORAY_PW>& a, int n) { return vint<CORAY_PW>(srl(a.lo, n), srl(a.hi, n)); }

CORAY_SIMD_INLINE vint<CORAY_PW>& operator+=(vint<CORAY_PW>& a, const vint<CORAY_PW>& b) { return a = a + b; }
CORAY_SIMD_INLINE vint<CORAY_PW>& operator-=(vint<CORAY_PW>& a, const vint<CORAY_PW>& b) { return a = a - b; }
CORAY_SIMD_INLINE vint<CORAY_PW>& operator*=(vint<CORAY_PW>& a, const vint<CORAY_PW>& b) { return a = a * b; }
CORAY_SIMD_INLINE vint<CORAY_PW>& operator&=(vint<CORAY_PW>& a, const vint<CORAY_PW>& b) { return a = a & b; }
CORAY_SIMD_INLINE vint<CORAY_PW>& operator|=(vint<CORAY_PW>& a, const vint<CORAY_PW>& b) { return a = a | b; }
CORAY_SIMD_INLINE vint<CORAY_PW>& operator^=(vint<CORAY_PW>& a, const vint<CORAY_PW>& b) { return a = a ^ b; }
CORAY_SIMD_INLINE vint<CORAY_PW>& operator<<=(vint<CORAY_PW>& a, int n) { return a = a << n; }
CORAY_SIMD_INLINE vint<CORAY_PW>& operator>>=(vint<CORAY_PW>& a, int n) { return a = a >> n; }

// ---------------------------------------------------------------------------
// Select
CORAY_SIMD_INLINE vint<CORAY_PW> select(const vmask<CORAY_PW>& m, const vint<CORAY_PW>& a, const vint<CORAY_PW>& b) {
  return vint<CORAY_PW>(select(m.lo, a.lo, b.lo), select(m.hi, a.hi, b.hi));
}

// ---------------------------------------------------------------------------
// Reductions (reduce_add wraps modulo 2^32): the halves are combined lane-wise first.
CORAY_SIMD_INLINE int32_t reduce_add(const vint<CORAY_PW>& a) { return reduce_add(a.lo + a.hi); }
CORAY_SIMD_INLINE int32_t reduce_min(const vint<CORAY_PW>& a) { return reduce_min(min(a.lo, a.hi)); }
CORAY_SIMD_INLINE int32_t reduce_max(const vint<CORAY_PW>& a) { return reduce_max(max(a.lo, a.hi)); }

// ---------------------------------------------------------------------------
// Gather: base[index]; the masked form gives 0 in inactive lanes and reads nothing there.
CORAY_SIMD_INLINE vint<CORAY_PW> gather(const int32_t* base, const vint<CORAY_PW>& index) {
  return vint<CORAY_PW>(gather(base, index.lo), gather(base, index.hi));
}
CORAY_SIMD_INLINE vint<CORAY_PW> gather(const vmask<CORAY_PW>& m, const int32_t* base, const vint<CORAY_PW>& index) {
  return vint<CORAY_PW>(gather(m.lo, base, index.lo), gather(m.hi, base, index.hi));
}

CORAY_ISA_END

#undef CORAY_HW
