// vfloat<CORAY_PW> as a pair of native vfloat<CORAY_PW / 2> halves (lanes 0..W/2-1 in
// lo), so that kernels can use packets wider than the native SIMD width. Lane semantics
// are those of the halves (and of vfloat<1>). Not a standalone header: included by
// vfloat8_sse4.h (W = 8) and vfloat16_avx2.h (W = 16) with CORAY_PW defined; no
// include guard on purpose.
#ifndef CORAY_PW
#error "vfloat_pair_impl.h is included by the vfloat<W> pair headers only"
#endif
#define CORAY_HW (CORAY_PW / 2)

CORAY_ISA_BEGIN

template <> struct vfloat<CORAY_PW> {
  vfloat<CORAY_HW> lo, hi;

  // -------------------------------------------------------------------------
  // Constructors / casts
  vfloat() = default;
  CORAY_SIMD_INLINE vfloat(float f) : lo(f), hi(f) {}
  CORAY_SIMD_INLINE vfloat(const vfloat<CORAY_HW>& l, const vfloat<CORAY_HW>& h) : lo(l), hi(h) {}

  // -------------------------------------------------------------------------
  // Constants
  static CORAY_SIMD_INLINE vfloat zero() { return vfloat(vfloat<CORAY_HW>::zero(), vfloat<CORAY_HW>::zero()); }
  static CORAY_SIMD_INLINE vfloat one() { return vfloat(vfloat<CORAY_HW>::one(), vfloat<CORAY_HW>::one()); }
  static CORAY_SIMD_INLINE vfloat pos_inf() { return vfloat(vfloat<CORAY_HW>::pos_inf(), vfloat<CORAY_HW>::pos_inf()); }
  static CORAY_SIMD_INLINE vfloat neg_inf() { return vfloat(vfloat<CORAY_HW>::neg_inf(), vfloat<CORAY_HW>::neg_inf()); }
  static CORAY_SIMD_INLINE vfloat nan() { return vfloat(vfloat<CORAY_HW>::nan(), vfloat<CORAY_HW>::nan()); }
  static CORAY_SIMD_INLINE vfloat step() {
    return vfloat(vfloat<CORAY_HW>::step(), vfloat<CORAY_HW>::step() + vfloat<CORAY_HW>(static_cast<float>(CORAY_HW)));
  }

  // -------------------------------------------------------------------------
  // Loads (load: aligned to 4*W bytes; masked: inactive lanes are 0 and not read)
  static CORAY_SIMD_INLINE vfloat load(const float* p) { return vfloat(vfloat<CORAY_HW>::load(p), vfloat<CORAY_HW>::load(p + CORAY_HW)); }
  static CORAY_SIMD_INLINE vfloat loadu(const float* p) { return vfloat(vfloat<CORAY_HW>::loadu(p), vfloat<CORAY_HW>::loadu(p + CORAY_HW)); }
  static CORAY_SIMD_INLINE vfloat load(const vmask<CORAY_PW>& m, const float* p) {
    return vfloat(vfloat<CORAY_HW>::load(m.lo, p), vfloat<CORAY_HW>::load(m.hi, p + CORAY_HW));
  }
  static CORAY_SIMD_INLINE vfloat loadu(const vmask<CORAY_PW>& m, const float* p) {
    return vfloat(vfloat<CORAY_HW>::loadu(m.lo, p), vfloat<CORAY_HW>::loadu(m.hi, p + CORAY_HW));
  }
  static CORAY_SIMD_INLINE vfloat broadcast(const float* p) { return vfloat(*p); }

  // -------------------------------------------------------------------------
  // Element access
  CORAY_SIMD_INLINE float operator[](int i) const { return i < CORAY_HW ? lo[i] : hi[i - CORAY_HW]; }
};

CORAY_SIMD_INLINE void insert(vfloat<CORAY_PW>& a, int i, float x) {
  if (i < CORAY_HW) insert(a.lo, i, x); else insert(a.hi, i - CORAY_HW, x);
}

// ---------------------------------------------------------------------------
// Stores (store: aligned to 4*W bytes; masked: inactive lanes are not written)
CORAY_SIMD_INLINE void store(float* p, const vfloat<CORAY_PW>& a) { store(p, a.lo); store(p + CORAY_HW, a.hi); }
CORAY_SIMD_INLINE void storeu(float* p, const vfloat<CORAY_PW>& a) { storeu(p, a.lo); storeu(p + CORAY_HW, a.hi); }
CORAY_SIMD_INLINE void store(const vmask<CORAY_PW>& m, float* p, const vfloat<CORAY_PW>& a) {
  store(m.lo, p, a.lo); store(m.hi, p + CORAY_HW, a.hi);
}
CORAY_SIMD_INLINE void storeu(const vmask<CORAY_PW>& m, float* p, const vfloat<CORAY_PW>& a) {
  storeu(m.lo, p, a.lo); storeu(m.hi, p + CORAY_HW, a.hi);
}

// ---------------------------------------------------------------------------
// Casts and conversions
CORAY_SIMD_INLINE vfloat<CORAY_PW> asFloat(const vint<CORAY_PW>& a) { return vfloat<CORAY_PW>(asFloat(a.lo), asFloat(a.hi)); }
CORAY_SIMD_INLINE vint<CORAY_PW> asInt(const vfloat<CORAY_PW>& a) { return vint<CORAY_PW>(asInt(a.lo), asInt(a.hi)); }
CORAY_SIMD_INLINE vfloat<CORAY_PW> toFloat(const vint<CORAY_PW>& a) { return vfloat<CORAY_PW>(toFloat(a.lo), toFloat(a.hi)); }
// Truncating; NaN and values outside the int32 range give INT32_MIN.
CORAY_SIMD_INLINE vint<CORAY_PW> toInt(const vfloat<CORAY_PW>& a) { return vint<CORAY_PW>(toInt(a.lo), toInt(a.hi)); }

// ---------------------------------------------------------------------------
// Arithmetic operators
#define CORAY_PAIR_F_UNOP(op) \
  CORAY_SIMD_INLINE vfloat<CORAY_PW> op(const vfloat<CORAY_PW>& a) { return vfloat<CORAY_PW>(op(a.lo), op(a.hi)); }
#define CORAY_PAIR_F_BINOP(R, op) \
  CORAY_SIMD_INLINE R op(const vfloat<CORAY_PW>& a, const vfloat<CORAY_PW>& b) { return R(op(a.lo, b.lo), op(a.hi, b.hi)); }
#define CORAY_PAIR_F_TRIOP(op) \
  CORAY_SIMD_INLINE vfloat<CORAY_PW> op(const vfloat<CORAY_PW>& a, const vfloat<CORAY_PW>& b, const vfloat<CORAY_PW>& c) { \
    return vfloat<CORAY_PW>(op(a.lo, b.lo, c.lo), op(a.hi, b.hi, c.hi)); }
CORAY_SIMD_INLINE vfloat<CORAY_PW> operator+(const vfloat<CORAY_PW>& a) { return a; }
CORAY_PAIR_F_UNOP(operator-)
CORAY_PAIR_F_BINOP(vfloat<CORAY_PW>, operator+)
CORAY_PAIR_F_BINOP(vfloat<CORAY_PW>, operator-)
CORAY_PAIR_F_BINOP(vfloat<CORAY_PW>, operator*)
CORAY_PAIR_F_BINOP(vfloat<CORAY_PW>, operator/)
CORAY_SIMD_INLINE vfloat<CORAY_PW>& operator+=(vfloat<CORAY_PW>& a, const vfloat<CORAY_PW>& b) { return a = a + b; }
CORAY_SIMD_INLINE vfloat<CORAY_PW>& operator-=(vfloat<CORAY_PW>& a, const vfloat<CORAY_PW>& b) { return a = a - b; }
CORAY_SIMD_INLINE vfloat<CORAY_PW>& operator*=(vfloat<CORAY_PW>& a, const vfloat<CORAY_PW>& b) { return a = a * b; }
CORAY_SIMD_INLINE vfloat<CORAY_PW>& operator/=(vfloat<CORAY_PW>& a, const vfloat<CORAY_PW>& b) { return a = a / b; }

CORAY_PAIR_F_BINOP(vfloat<CORAY_PW>, min)
CORAY_PAIR_F_BINOP(vfloat<CORAY_PW>, max)
CORAY_PAIR_F_UNOP(abs)
CORAY_PAIR_F_UNOP(sqrt)
CORAY_PAIR_F_UNOP(rcp_fast)
CORAY_PAIR_F_UNOP(rcp)
CORAY_PAIR_F_UNOP(rsqrt)
CORAY_PAIR_F_UNOP(floor)
CORAY_PAIR_F_UNOP(ceil)
CORAY_PAIR_F_UNOP(trunc)
CORAY_PAIR_F_UNOP(round)
CORAY_PAIR_F_TRIOP(madd)
CORAY_PAIR_F_TRIOP(msub)
CORAY_PAIR_F_TRIOP(nmadd)
CORAY_PAIR_F_TRIOP(nmsub)

// ---------------------------------------------------------------------------
// Sign helpers
CORAY_SIMD_INLINE vmask<CORAY_PW> signbit_mask(const vfloat<CORAY_PW>& a) { return vmask<CORAY_PW>(signbit_mask(a.lo), signbit_mask(a.hi)); }
CORAY_PAIR_F_BINOP(vfloat<CORAY_PW>, xorsign)
CORAY_PAIR_F_BINOP(vfloat<CORAY_PW>, copysign)

// ---------------------------------------------------------------------------
// Comparisons (ordered: false when either is NaN, except != which is then true), select
CORAY_PAIR_F_BINOP(vmask<CORAY_PW>, operator==)
CORAY_PAIR_F_BINOP(vmask<CORAY_PW>, operator!=)
CORAY_PAIR_F_BINOP(vmask<CORAY_PW>, operator<)
CORAY_PAIR_F_BINOP(vmask<CORAY_PW>, operator<=)
CORAY_PAIR_F_BINOP(vmask<CORAY_PW>, operator>)
CORAY_PAIR_F_BINOP(vmask<CORAY_PW>, operator>=)
CORAY_SIMD_INLINE vmask<CORAY_PW> isnan(const vfloat<CORAY_PW>& a) { return vmask<CORAY_PW>(isnan(a.lo), isnan(a.hi)); }
CORAY_SIMD_INLINE vmask<CORAY_PW> isfinite(const vfloat<CORAY_PW>& a) { return vmask<CORAY_PW>(isfinite(a.lo), isfinite(a.hi)); }
CORAY_SIMD_INLINE vfloat<CORAY_PW> select(const vmask<CORAY_PW>& m, const vfloat<CORAY_PW>& a, const vfloat<CORAY_PW>& b) {
  return vfloat<CORAY_PW>(select(m.lo, a.lo, b.lo), select(m.hi, a.hi, b.hi));
}
#undef CORAY_PAIR_F_UNOP
#undef CORAY_PAIR_F_BINOP
#undef CORAY_PAIR_F_TRIOP

// ---------------------------------------------------------------------------
// Reductions; the masked forms reduce over the valid lanes only and return the
// identity (+inf for min, -inf for max, 0 for add) when none is valid. The halves are
// combined lane-wise first.
CORAY_SIMD_INLINE float reduce_min(const vfloat<CORAY_PW>& a) { return reduce_min(min(a.lo, a.hi)); }
CORAY_SIMD_INLINE float reduce_max(const vfloat<CORAY_PW>& a) { return reduce_max(max(a.lo, a.hi)); }
CORAY_SIMD_INLINE float reduce_add(const vfloat<CORAY_PW>& a) { return reduce_add(a.lo + a.hi); }
CORAY_SIMD_INLINE float reduce_min(const vmask<CORAY_PW>& m, const vfloat<CORAY_PW>& a) { return reduce_min(select(m, a, vfloat<CORAY_PW>::pos_inf())); }
CORAY_SIMD_INLINE float reduce_max(const vmask<CORAY_PW>& m, const vfloat<CORAY_PW>& a) { return reduce_max(select(m, a, vfloat<CORAY_PW>::neg_inf())); }
CORAY_SIMD_INLINE float reduce_add(const vmask<CORAY_PW>& m, const vfloat<CORAY_PW>& a) { return reduce_add(select(m, a, vfloat<CORAY_PW>::zero())); }

// ---------------------------------------------------------------------------
// Gather: base[index]; the masked form gives 0 in inactive lanes and reads nothing there.
CORAY_SIMD_INLINE vfloat<CORAY_PW> gather(const float* base, const vint<CORAY_PW>& index) {
  return vfloat<CORAY_PW>(gather(base, index.lo), gather(base, index.hi));
}
CORAY_SIMD_INLINE vfloat<CORAY_PW> gather(const vmask<CORAY_PW>& m, const float* base, const vint<CORAY_PW>& index) {
  return vfloat<CORAY_PW>(gather(m.lo, base, index.lo), gather(m.hi, base, index.hi));
}

CORAY_ISA_END

#undef CORAY_HW
